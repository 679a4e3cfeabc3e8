// ParaView output (dem/io/vtk.h): every file is parsed by libxml2 (a strict XML parser) and checked
// against VTK's PolyData and Collection layouts (counts, offsets, connectivity, array sizes), and the
// values read back are the system's: a bond with a known load shows its tension, shear, bending and
// twist. The checker itself is shown to reject a truncated file and inconsistent counts.
#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dem/io/vtk.h"
#include "dem/system.h"

using namespace straw::dem;
namespace fs = std::filesystem;

namespace {

std::string attr(xmlNode* n, const char* name) {
  xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
  if (!v) return "";
  std::string s(reinterpret_cast<const char*>(v));
  xmlFree(v);
  return s;
}
std::string name_of(xmlNode* n) { return reinterpret_cast<const char*>(n->name); }
std::vector<xmlNode*> children(xmlNode* n, const std::string& name) {
  std::vector<xmlNode*> out;
  for (xmlNode* c = n->children; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE && name_of(c) == name) out.push_back(c);
  return out;
}
xmlNode* only_child(xmlNode* n, const std::string& name) {
  const auto c = children(n, name);
  if (c.size() != 1)
    throw std::runtime_error("<" + name_of(n) + "> has " + std::to_string(c.size()) + " <" + name + ">");
  return c[0];
}
long to_long(const std::string& s, const std::string& what) {
  std::size_t used = 0;
  const long v = std::stol(s, &used);
  if (used != s.size() || v < 0) throw std::runtime_error(what + " = '" + s + "' is not a count");
  return v;
}

/// A parsed XML document; throws with the parser's message when it is not well-formed.
struct Doc {
  xmlDoc* doc = nullptr;
  explicit Doc(const fs::path& p) {
    doc = xmlReadFile(p.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    if (!doc) {
      const xmlError* e = xmlGetLastError();
      throw std::runtime_error(p.string() + ": not well-formed XML" + (e ? std::string(": ") + e->message : ""));
    }
  }
  ~Doc() { xmlFreeDoc(doc); }
  xmlNode* root() const { return xmlDocGetRootElement(doc); }
};

struct Array {
  int components = 1;
  std::vector<double> values;
};

Array read_array(xmlNode* a) {
  if (attr(a, "format") != "ascii") throw std::runtime_error("DataArray format is not ascii");
  Array r;
  const std::string nc = attr(a, "NumberOfComponents");
  r.components = nc.empty() ? 1 : static_cast<int>(to_long(nc, "NumberOfComponents"));
  xmlChar* text = xmlNodeGetContent(a);
  std::istringstream in(reinterpret_cast<const char*>(text));
  xmlFree(text);
  std::string tok;
  while (in >> tok) {
    std::size_t used = 0;
    r.values.push_back(std::stod(tok, &used));
    if (used != tok.size()) throw std::runtime_error("DataArray value '" + tok + "' is not a number");
  }
  return r;
}

/// A VTK XML PolyData file, checked for consistency: one Piece, Points with 3 x NumberOfPoints
/// values, Verts/Lines whose offsets end at the connectivity's size and index existing points,
/// every point (cell) array with one tuple per point (cell).
struct PolyData {
  long points = 0, verts = 0, lines = 0, polys = 0;
  std::vector<double> xyz;
  std::vector<long> line_connectivity;
  std::map<std::string, Array> point_data, cell_data;
};

std::vector<long> read_cells(xmlNode* piece, const char* block, long n, long points) {
  const auto b = children(piece, block);
  if (n == 0 && b.empty()) return {};
  if (b.size() != 1) throw std::runtime_error(std::string("no single <") + block + ">");
  std::map<std::string, Array> arrays;
  for (xmlNode* a : children(b[0], "DataArray")) arrays[attr(a, "Name")] = read_array(a);
  if (!arrays.count("connectivity") || !arrays.count("offsets"))
    throw std::runtime_error(std::string(block) + ": connectivity or offsets missing");
  const auto& off = arrays["offsets"].values;
  const auto& con = arrays["connectivity"].values;
  if (static_cast<long>(off.size()) != n) throw std::runtime_error(std::string(block) + ": offsets != cell count");
  double prev = 0;
  for (double o : off) {
    if (o <= prev) throw std::runtime_error(std::string(block) + ": offsets not increasing");
    prev = o;
  }
  if (n > 0 && off.back() != static_cast<double>(con.size()))
    throw std::runtime_error(std::string(block) + ": last offset != connectivity size");
  std::vector<long> c;
  for (double i : con) {
    if (i < 0 || i >= points || i != std::floor(i)) throw std::runtime_error(std::string(block) + ": bad point index");
    c.push_back(static_cast<long>(i));
  }
  return c;
}

PolyData read_polydata(const fs::path& p) {
  Doc d(p);
  xmlNode* root = d.root();
  if (name_of(root) != "VTKFile" || attr(root, "type") != "PolyData")
    throw std::runtime_error(p.string() + ": root is not <VTKFile type=\"PolyData\">");
  xmlNode* piece = only_child(only_child(root, "PolyData"), "Piece");
  PolyData r;
  r.points = to_long(attr(piece, "NumberOfPoints"), "NumberOfPoints");
  r.verts = to_long(attr(piece, "NumberOfVerts"), "NumberOfVerts");
  r.lines = to_long(attr(piece, "NumberOfLines"), "NumberOfLines");
  r.polys = to_long(attr(piece, "NumberOfPolys"), "NumberOfPolys");
  const Array xyz = read_array(only_child(only_child(piece, "Points"), "DataArray"));
  if (xyz.components != 3 || static_cast<long>(xyz.values.size()) != 3 * r.points)
    throw std::runtime_error(p.string() + ": Points do not hold 3 x NumberOfPoints values");
  r.xyz = xyz.values;
  read_cells(piece, "Verts", r.verts, r.points);
  r.line_connectivity = read_cells(piece, "Lines", r.lines, r.points);
  read_cells(piece, "Polys", r.polys, r.points);
  auto read_data = [&](const char* block, long tuples, std::map<std::string, Array>& out) {
    for (xmlNode* b : children(piece, block))
      for (xmlNode* a : children(b, "DataArray")) {
        Array arr = read_array(a);
        if (static_cast<long>(arr.values.size()) != arr.components * tuples)
          throw std::runtime_error(p.string() + ": " + block + " " + attr(a, "Name") + " has " +
                                   std::to_string(arr.values.size()) + " values for " + std::to_string(tuples));
        out[attr(a, "Name")] = std::move(arr);
      }
  };
  read_data("PointData", r.points, r.point_data);
  read_data("CellData", r.verts + r.lines + r.polys, r.cell_data);
  return r;
}

/// Two bodies 1.5 mm apart along x, a sphere on each, one bond between their centres.
System bonded_pair() {
  System s;
  RigidBody b;
  b.mass = 1e-6;
  b.principal_inertia = Vec3::Constant(1e-12);
  s.add_body(b);
  b.x = Vec3(1.5e-3, 0, 0);
  b.v = Vec3(0, 0, -0.01);
  s.add_body(b);
  s.add_sphere(0, Vec3::Zero(), 1e-3);
  s.add_sphere(1, Vec3::Zero(), 1e-3);
  s.bonds.add(0, 1, Vec3::Zero(), Vec3::Zero(), s.bodies, 7);
  // The force on body b: pulled back towards a by 2 N (tension), pushed up by 0.5 N (shear);
  // the moment: 0.003 N m about the axis (twist), 0.004 N m about z (bending).
  s.bonds.force[0] = Vec3(-2.0, 0.5, 0);
  s.bonds.moment[0] = Vec3(0.003, 0, 0.004);
  return s;
}

// A folder of this process: ctest runs the tests of this file in parallel processes (and other
// checkouts may run them at the same time), so a shared folder would be removed under a running test.
const fs::path scratch = fs::temp_directory_path() / ("straw_paraview_test_" + std::to_string(::getpid()));
struct RemoveScratchAtExit {
  ~RemoveScratchAtExit() {
    std::error_code ec;
    fs::remove_all(scratch, ec);
  }
} remove_scratch_at_exit;

}  // namespace

TEST(ParaView, BondsCarryTheirLoadsAsCellData) {
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  const System s = bonded_pair();
  write_vtp_bonds((scratch / "bonds.vtp").string(), s);
  const PolyData d = read_polydata(scratch / "bonds.vtp");
  ASSERT_EQ(d.lines, 1);
  ASSERT_EQ(d.points, 2);
  EXPECT_EQ(d.line_connectivity, (std::vector<long>{0, 1}));
  EXPECT_DOUBLE_EQ(d.xyz[3], 1.5e-3);  // the second anchor
  EXPECT_DOUBLE_EQ(d.cell_data.at("normal_force_N").values[0], 2.0);  // tension positive
  EXPECT_DOUBLE_EQ(d.cell_data.at("shear_force_N").values[0], 0.5);
  EXPECT_DOUBLE_EQ(d.cell_data.at("twist_moment_N_m").values[0], 0.003);
  EXPECT_DOUBLE_EQ(d.cell_data.at("bending_moment_N_m").values[0], 0.004);
  EXPECT_EQ(d.cell_data.at("force_N").components, 3);
  EXPECT_EQ(d.cell_data.at("force_N").values, (std::vector<double>{-2.0, 0.5, 0}));
  EXPECT_EQ(d.cell_data.at("broken").values[0], 0);
  EXPECT_EQ(d.cell_data.at("interface").values[0], 7);
}

TEST(ParaView, SpheresCarryRadiusBodyAndVelocity) {
  fs::create_directories(scratch);
  const System s = bonded_pair();
  write_vtp_particles((scratch / "particles.vtp").string(), s);
  const PolyData d = read_polydata(scratch / "particles.vtp");
  ASSERT_EQ(d.points, 2);
  ASSERT_EQ(d.verts, 2);
  EXPECT_EQ(d.point_data.at("radius_m").values, (std::vector<double>{1e-3, 1e-3}));
  EXPECT_EQ(d.point_data.at("body").values, (std::vector<double>{0, 1}));
  EXPECT_EQ(d.point_data.at("velocity_m_per_s").values, (std::vector<double>{0, 0, 0, 0, 0, -0.01}));
}

TEST(ParaView, CollectionListsEverySnapshotWithItsTime) {
  const fs::path dir = scratch / "series";
  fs::remove_all(dir);
  System s = bonded_pair();
  ParaViewSeries series(dir.string());
  series.write(s, 0.0);
  s.bonds.broken[0] = 1;
  series.write(s, 0.25);
  EXPECT_EQ(series.collection_path(), (dir / "dem.pvd").string());
  Doc pvd(dir / "dem.pvd");
  ASSERT_EQ(name_of(pvd.root()), "VTKFile");
  EXPECT_EQ(attr(pvd.root(), "type"), "Collection");
  const auto sets = children(only_child(pvd.root(), "Collection"), "DataSet");
  ASSERT_EQ(sets.size(), 6u);  // two snapshots x (particles, bonds, walls)
  const std::vector<std::string> files = {"particles_0000.vtp", "bonds_0000.vtp", "walls_0000.vtp",
                                          "particles_0001.vtp", "bonds_0001.vtp", "walls_0001.vtp"};
  for (std::size_t k = 0; k < sets.size(); ++k) {
    EXPECT_EQ(attr(sets[k], "file"), files[k]);
    EXPECT_EQ(attr(sets[k], "part"), std::to_string(k % 3));
    EXPECT_DOUBLE_EQ(std::stod(attr(sets[k], "timestep")), k < 3 ? 0.0 : 0.25);
    EXPECT_NO_THROW(read_polydata(dir / files[k])) << files[k];
  }
  EXPECT_EQ(read_polydata(dir / "bonds_0001.vtp").cell_data.at("broken").values[0], 1);
}

TEST(ParaView, TheCheckerRejectsBrokenFiles) {
  fs::create_directories(scratch);
  write_vtp_bonds((scratch / "good.vtp").string(), bonded_pair());
  std::ifstream in(scratch / "good.vtp");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(scratch / "truncated.vtp") << text.substr(0, text.size() / 2);
  EXPECT_THROW(read_polydata(scratch / "truncated.vtp"), std::runtime_error);
  std::string wrong = text;
  wrong.replace(wrong.find("NumberOfLines=\"1\""), 17, "NumberOfLines=\"2\"");
  std::ofstream(scratch / "counts.vtp") << wrong;
  EXPECT_THROW(read_polydata(scratch / "counts.vtp"), std::runtime_error);
}

// The real program: `straw dem --out` writes the series, summary.json names its collection, and
// every file of it parses.
TEST(ParaView, DemRunWritesAWellFormedSeries) {
  const fs::path dir = scratch / "run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream src(fs::path(STRAW_SOURCE_DIR) / "cases/verification/dem_axis_topology.toml");
  ASSERT_TRUE(src) << "the verification case is missing";
  const std::string cmd = std::string(STRAW_BINARY) + " dem " + STRAW_SOURCE_DIR +
                          "/cases/verification/dem_axis_topology.toml --out " + (dir / "out").string() +
                          " --quiet > " + (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream js(dir / "out/summary.json");
  EXPECT_EQ(nlohmann::json::parse(js).value("pvd", ""), "vtk/dem.pvd");
  Doc pvd(dir / "out/vtk/dem.pvd");
  const auto sets = children(only_child(pvd.root(), "Collection"), "DataSet");
  ASSERT_GE(sets.size(), 6u);
  double last_time = -1;
  for (xmlNode* set : sets) {
    const PolyData d = read_polydata(dir / "out/vtk" / attr(set, "file"));
    EXPECT_GT(d.points, 0) << attr(set, "file");
    const double t = std::stod(attr(set, "timestep"));
    EXPECT_GE(t, last_time);
    last_time = t;
  }
  EXPECT_GT(last_time, 0.0);  // the snapshots span the loading
  // The last walls: two supports (a quad each) and the indenter (32 facets), which the straw
  // pushes up (the force on the wall, +z) by the load of the curve's end.
  const PolyData walls = read_polydata(dir / "out/vtk" / attr(sets.back(), "file"));
  ASSERT_EQ(walls.polys, 2 + 32);
  const auto& wall = walls.cell_data.at("wall").values;
  const auto& force = walls.cell_data.at("force_N").values;
  EXPECT_EQ(wall.front(), 0);
  EXPECT_EQ(wall.back(), 2);
  EXPECT_GT(force[3 * 33 + 2], 0.0) << "the indenter's vertical force";
  EXPECT_LT(force[2], 0.0) << "a support's vertical force";
}
