#include "dem/io/vtk.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <iomanip>
#include <sstream>

#include "cases/src/results.h"

namespace straw::dem {

namespace {

// VTK XML PolyData, ASCII (https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html).
// Every name written here is a fixed identifier, so no XML escaping is needed.
struct PolyData {
  std::ostringstream o;
  PolyData(std::size_t points, std::size_t verts, std::size_t lines, std::size_t polys = 0) {
    o << std::setprecision(9);
    o << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"" << verts << "\" NumberOfLines=\"" << lines
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << polys << "\">\n";
  }
  void open(const char* type, const char* name, int components) {
    o << "<DataArray type=\"" << type << "\"" << (name ? std::string(" Name=\"") + name + "\"" : std::string())
      << " NumberOfComponents=\"" << components << "\" format=\"ascii\">\n";
  }
  void close() { o << "</DataArray>\n"; }
  template <class F>
  void scalars(const char* type, const char* name, std::size_t n, F value) {
    open(type, name, 1);
    for (std::size_t i = 0; i < n; ++i) o << value(i) << '\n';
    close();
  }
  template <class F>
  void vectors(const char* name, std::size_t n, F value) {
    open("Float64", name, 3);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 v = value(i);
      o << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    close();
  }
  // A cell block (Verts or Lines) of n cells with k points each, the points numbered in order.
  void cells(const char* block, std::size_t n, std::size_t k) {
    o << "<" << block << ">\n";
    scalars("Int64", "connectivity", n * k, [](std::size_t i) { return i; });
    scalars("Int64", "offsets", n, [k](std::size_t i) { return (i + 1) * k; });
    o << "</" << block << ">\n";
  }
  std::string finish() {
    o << "</Piece>\n</PolyData>\n</VTKFile>\n";
    return o.str();
  }
};

}  // namespace

void write_vtp_particles(const std::string& path, const System& s) {
  const std::size_t n = s.spheres.size();
  PolyData d(n, n, 0);
  d.o << "<PointData Scalars=\"radius_m\" Vectors=\"velocity_m_per_s\">\n";
  d.scalars("Float64", "radius_m", n, [&](std::size_t i) { return s.spheres[i].radius; });
  d.scalars("Int32", "body", n, [&](std::size_t i) { return s.spheres[i].body; });
  d.vectors("velocity_m_per_s", n, [&](std::size_t i) {
    const auto& sp = s.spheres[i];
    const auto& b = s.bodies[sp.body];
    return Vec3(b.v + b.w.cross(b.rotation() * sp.local));
  });
  d.o << "</PointData>\n<Points>\n";
  d.vectors(nullptr, n, [&](std::size_t i) { return s.sphere_position(static_cast<int>(i)); });
  d.o << "</Points>\n";
  d.cells("Verts", n, 1);
  write_file_atomic(path, d.finish());
}

void write_vtp_bonds(const std::string& path, const System& s) {
  const BondSet& B = s.bonds;
  const std::size_t n = B.size();
  std::vector<Vec3> xa(n), xb(n), axis(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = s.bodies[B.body_a[i]];
    const auto& b = s.bodies[B.body_b[i]];
    xa[i] = a.x + a.rotation() * B.anchor_a[i];
    xb[i] = b.x + b.rotation() * B.anchor_b[i];
    const Vec3 ab = xb[i] - xa[i];
    axis[i] = ab.norm() > 0 ? Vec3(ab.normalized()) : B.axis[i];
  }
  // The split of parallel_bond.cpp's Eq. 4-5 check: tension along the axis a -> b (the stored
  // force acts on b), shear across it; twist about the axis, bending across it.
  const auto normal_force = [&](std::size_t i) { return -B.force[i].dot(axis[i]); };
  const auto shear_force = [&](std::size_t i) {
    return (B.force[i] - B.force[i].dot(axis[i]) * axis[i]).norm();
  };
  const auto twist = [&](std::size_t i) { return B.moment[i].dot(axis[i]); };
  const auto bending = [&](std::size_t i) { return (B.moment[i] - twist(i) * axis[i]).norm(); };

  PolyData d(2 * n, 0, n);
  d.o << "<CellData Scalars=\"normal_force_N\">\n";
  d.scalars("Float64", "normal_force_N", n, normal_force);
  d.scalars("Float64", "shear_force_N", n, shear_force);
  d.scalars("Float64", "bending_moment_N_m", n, bending);
  d.scalars("Float64", "twist_moment_N_m", n, twist);
  d.vectors("force_N", n, [&](std::size_t i) { return B.force[i]; });
  d.vectors("moment_N_m", n, [&](std::size_t i) { return B.moment[i]; });
  d.scalars("UInt8", "broken", n, [&](std::size_t i) { return int(B.broken[i]); });
  d.scalars("Int32", "interface", n, [&](std::size_t i) { return B.tag[i]; });
  d.o << "</CellData>\n<Points>\n";
  d.vectors(nullptr, 2 * n, [&](std::size_t i) { return i % 2 == 0 ? xa[i / 2] : xb[i / 2]; });
  d.o << "</Points>\n";
  d.cells("Lines", n, 2);
  write_file_atomic(path, d.finish());
}

void write_vtp_walls(const std::string& path, const System& s) {
  // Walls are unbounded in one or two directions; they are drawn over the spheres' reach (their
  // extent from the wall's origin along each drawn direction, x 1.5).
  auto reach = [&](const Wall& w, const Vec3& dir) {
    double r = 0;
    for (std::size_t i = 0; i < s.spheres.size(); ++i)
      r = std::max(r, std::abs((s.sphere_position(static_cast<int>(i)) - w.origin).dot(dir)) + s.spheres[i].radius);
    return 1.5 * std::max(r, 1e-9);
  };
  std::vector<std::array<Vec3, 4>> quads;
  std::vector<int> owner;
  for (std::size_t k = 0; k < s.walls.size(); ++k) {
    const Wall& w = s.walls[k];
    if (w.kind == Wall::Kind::cylinder) {
      const Vec3 a = w.along.normalized();
      const Vec3 u = a.unitOrthogonal(), v = a.cross(u);
      const double h = reach(w, a);
      const int n = 32;
      for (int i = 0; i < n; ++i) {
        const double t0 = 2 * std::numbers::pi * i / n, t1 = 2 * std::numbers::pi * (i + 1) / n;
        const Vec3 r0 = w.radius * (std::cos(t0) * u + std::sin(t0) * v);
        const Vec3 r1 = w.radius * (std::cos(t1) * u + std::sin(t1) * v);
        quads.push_back({w.origin + r0 - h * a, w.origin + r1 - h * a, w.origin + r1 + h * a, w.origin + r0 + h * a});
        owner.push_back(static_cast<int>(k));
      }
    } else {
      const Vec3 n = w.normal.normalized();
      const Vec3 a = w.kind == Wall::Kind::strip ? w.along.normalized() : n.unitOrthogonal();
      const Vec3 b = n.cross(a);
      const double lo = w.kind == Wall::Kind::strip ? w.s_min : -reach(w, a);
      const double hi = w.kind == Wall::Kind::strip ? w.s_max : reach(w, a);
      const double h = reach(w, b);
      quads.push_back({w.origin + lo * a - h * b, w.origin + hi * a - h * b, w.origin + hi * a + h * b,
                       w.origin + lo * a + h * b});
      owner.push_back(static_cast<int>(k));
    }
  }
  const std::size_t n = quads.size();
  PolyData d(4 * n, 0, 0, n);
  d.o << "<CellData Scalars=\"wall\" Vectors=\"force_N\">\n";
  d.scalars("Int32", "wall", n, [&](std::size_t i) { return owner[i]; });
  d.vectors("force_N", n, [&](std::size_t i) { return s.walls[owner[i]].force; });
  d.vectors("velocity_m_per_s", n, [&](std::size_t i) { return s.walls[owner[i]].velocity; });
  d.o << "</CellData>\n<Points>\n";
  d.vectors(nullptr, 4 * n, [&](std::size_t i) { return quads[i / 4][i % 4]; });
  d.o << "</Points>\n";
  d.cells("Polys", n, 4);
  write_file_atomic(path, d.finish());
}

ParaViewSeries::ParaViewSeries(std::string dir) : dir_(std::move(dir)) { make_directories(dir_); }

void ParaViewSeries::write(const System& s, double time_s) {
  char stem[32];
  std::snprintf(stem, sizeof stem, "_%04d.vtp", snapshots());
  write_vtp_particles(dir_ + "/particles" + stem, s);
  write_vtp_bonds(dir_ + "/bonds" + stem, s);
  write_vtp_walls(dir_ + "/walls" + stem, s);
  times_s_.push_back(time_s);

  std::ostringstream o;
  o << std::setprecision(12);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
    << "<Collection>\n";
  for (std::size_t k = 0; k < times_s_.size(); ++k) {
    std::snprintf(stem, sizeof stem, "_%04zu.vtp", k);
    o << "<DataSet timestep=\"" << times_s_[k] << "\" part=\"0\" name=\"particles\" file=\"particles" << stem
      << "\"/>\n"
      << "<DataSet timestep=\"" << times_s_[k] << "\" part=\"1\" name=\"bonds\" file=\"bonds" << stem << "\"/>\n"
      << "<DataSet timestep=\"" << times_s_[k] << "\" part=\"2\" name=\"walls\" file=\"walls" << stem << "\"/>\n";
  }
  o << "</Collection>\n</VTKFile>\n";
  write_file_atomic(collection_path(), o.str());
}

}  // namespace straw::dem
