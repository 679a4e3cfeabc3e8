// Reading a tube case ([material], [fem]) and writing its results.  No deal.II in here.
#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cases/src/case_file.h"
#include "fem_reference/tube_bending.h"

namespace straw::fem {

TubeMaterial TubeMaterial::isotropic(double E, double nu) {
  TubeMaterial m;
  m.kind = Kind::isotropic;
  m.E_L_Pa = m.E_T_Pa = E;
  m.nu_LT = m.nu_TT = nu;
  m.G_LT_Pa = E / (2.0 * (1.0 + nu));
  return m;
}

TubeMaterial TubeMaterial::transversely_isotropic(double E_L, double E_T, double G_LT,
                                                  double nu_LT, double nu_TT) {
  TubeMaterial m;
  m.kind = Kind::transversely_isotropic;
  m.E_L_Pa = E_L;
  m.E_T_Pa = E_T;
  m.G_LT_Pa = G_LT;
  m.nu_LT = nu_LT;
  m.nu_TT = nu_TT;
  return m;
}

void TubeMaterial::check_positive_definite() const {
  // The normal-stress block of the compliance (the shear terms are positive by themselves).
  Eigen::Matrix3d S;
  S << 1 / E_T_Pa, -nu_TT / E_T_Pa, -nu_LT / E_L_Pa, -nu_TT / E_T_Pa, 1 / E_T_Pa, -nu_LT / E_L_Pa,
      -nu_LT / E_L_Pa, -nu_LT / E_L_Pa, 1 / E_L_Pa;
  Eigen::LLT<Eigen::Matrix3d> llt(S * E_L_Pa);
  if (!(E_L_Pa > 0 && E_T_Pa > 0 && G_LT_Pa > 0 && nu_TT > -1 && nu_TT < 1) ||
      llt.info() != Eigen::Success)
    throw std::invalid_argument(
        "the elastic constants give a compliance that is not positive definite (need "
        "1 - nu_TT > 2 nu_LT^2 E_T / E_L, -1 < nu_TT < 1, moduli > 0)");
}

static TubeMaterial read_material(const Table& root) {
  const Table t = root.table("material");
  const std::string model =
      t.choice_or("model", {"isotropic", "transversely_isotropic"}, "isotropic");
  TubeMaterial m;
  if (model == "isotropic") {
    m = TubeMaterial::isotropic(1e9 * t.number("E_GPa", positive), t.number("nu", poisson_ratio));
  } else {
    m = TubeMaterial::transversely_isotropic(
        1e9 * t.number("E_L_GPa", positive), 1e9 * t.number("E_T_GPa", positive),
        1e9 * t.number("G_LT_GPa", positive), t.number("nu_LT", Bounds{-1.0, 1.0, true, true}),
        t.number("nu_TT", Bounds{-1.0, 1.0, true, true}));
    try {
      m.check_positive_definite();
    } catch (const std::invalid_argument& e) {
      t.fail("nu_LT", e.what());
    }
  }
  t.finish();
  return m;
}

static std::vector<unsigned> read_levels(const Table& t, const char* key,
                                         std::vector<unsigned> fallback, double lo, double hi) {
  if (!t.has(key)) return fallback;
  std::vector<unsigned> out;
  for (double v : t.number_array(key, Bounds{lo, hi, false, false})) {
    if (v != std::floor(v)) t.fail(key, "must be integers");
    out.push_back(static_cast<unsigned>(v));
  }
  if (out.size() < 3) t.fail(key, "a convergence sequence needs at least three levels");
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i] <= out[i - 1]) t.fail(key, "levels must increase strictly");
  return out;
}

static FemSettings read_fem(const Table& root, const Specimen& sp, const Rig& rig) {
  FemSettings f;
  const auto opt = root.optional_table("fem");
  if (!opt) return f;
  const Table& t = *opt;
  const double deg = std::numbers::pi / 180.0;
  f.degree = static_cast<unsigned>(t.integer_or("degree", 2, 1, 6));
  f.mapping_degree = static_cast<unsigned>(t.integer_or("mapping_degree", 0, 0, 8));
  if (t.has("mapping_degree") && f.mapping_degree < 2)
    t.fail("mapping_degree", "must be >= 2: a linear mapping of the circle under-estimates I");
  f.refinement = static_cast<unsigned>(t.integer_or("refinement", 0, 0, 6));
  f.cells_around = static_cast<unsigned>(t.integer_or("cells_around", 16, 8, 1024));
  if (f.cells_around % 4 != 0) t.fail("cells_around", "must be a multiple of 4 (quarter model)");
  f.cells_through_wall = static_cast<unsigned>(t.integer_or("cells_through_wall", 1, 1, 64));
  f.axial_cell_m = 1e-3 * t.number_or("axial_cell_mm", 2.5, positive);
  f.load = t.choice_or("load", {"traction", "contact"}, "traction") == "contact"
               ? LoadModel::contact
               : LoadModel::traction;
  f.load_patch_length_m = 1e-3 * t.number_or("load_patch_length_mm", 2.0, positive);
  f.load_patch_angle_rad =
      deg * t.number_or("load_patch_angle_deg", 60.0, Bounds{0.0, 180.0, true, false});
  f.support_patch_length_m = 1e-3 * t.number_or("support_patch_length_mm", 1.0, positive);
  f.support_patch_angle_rad =
      deg * t.number_or("support_patch_angle_deg", 60.0, Bounds{0.0, 180.0, true, false});
  const std::string solver = t.choice_or("solver", {"auto", "direct", "cg_amg"}, "auto");
  f.solver = solver == "cg_amg"   ? SolverKind::cg_amg
             : solver == "direct" ? SolverKind::direct
                                  : SolverKind::automatic;
  f.assembly = t.choice_or("assembly", {"scalar_blocks", "vector_shapes"}, "scalar_blocks") == "vector_shapes"
                   ? AssemblyKind::vector_shapes
                   : AssemblyKind::scalar_blocks;
  f.solver_tolerance = t.number_or("solver_tolerance", 1e-12, Bounds{0.0, 1e-3, true, false});
  f.max_iterations = static_cast<unsigned>(t.integer_or("max_iterations", 5000, 1, 1000000));
  f.max_active_set_iterations =
      static_cast<unsigned>(t.integer_or("max_active_set_iterations", 40, 1, 1000));
  if (f.axial_cell_m > sp.length_m / 4)
    t.fail("axial_cell_mm", "larger than a quarter of the specimen length");
  const double z_s = rig.span_m / 2.0;
  if (f.load_patch_length_m / 2.0 + f.support_patch_length_m / 2.0 >= z_s)
    t.fail("load_patch_length_mm", "the load and support patches overlap (span too short)");
  if (z_s + f.support_patch_length_m / 2.0 > sp.length_m / 2.0 + 1e-12)
    t.fail("support_patch_length_mm",
           "the support patch reaches beyond the end of the specimen (overhang too short)");
  if (auto conv = t.optional_table("convergence")) {
    f.h_refinements = read_levels(*conv, "h_refinements", f.h_refinements, 0, 6);
    f.p_degrees = read_levels(*conv, "p_degrees", f.p_degrees, 1, 6);
    conv->finish();
  }
  t.finish();
  return f;
}

TubeCase read_tube_case(const Table& root) {
  TubeCase c;
  c.source = root.file();
  if (auto t = root.optional_table("case")) {
    c.name = t->string_or("name", "");
    (void)t->string_or("description", "");
    t->finish();
  }
  c.specimen = read_specimen(root);
  c.rig = read_rig(root, c.specimen);
  if (c.rig.gravity)
    root.table("rig").fail("gravity",
                           "the FE reference models the elastic response to the indenter load only; "
                           "`straw beam` gives the self-weight deflection (set gravity = false)");
  c.evaluation = read_evaluation(root);
  c.material = read_material(root);
  c.fem = read_fem(root, c.specimen, c.rig);
  return c;
}

TubeCase load_tube_case(const std::string& path) {
  const auto file = CaseFile::load(path);
  file->check_top_level(known_case_sections());
  return read_tube_case(file->root());
}

nlohmann::json TubeResult::to_json() const {
  nlohmann::json j;
  j["slope_load_N_per_mm"] = slope_load_N_per_m * 1e-3;
  j["slope_beam_N_per_mm"] = slope_beam_N_per_m * 1e-3;
  j["E_eq6_load_GPa"] = E_eq6_load_Pa * 1e-9;
  j["E_eq6_beam_GPa"] = E_eq6_beam_Pa * 1e-9;
  j["dofs"] = dofs;
  j["cells"] = cells;
  j["wall_s"] = wall_s;
  j["assemble_s"] = assemble_s;
  j["solve_s"] = solve_s;
  j["solver_iterations"] = solver_iterations;
  j["active_set_iterations"] = active_set_iterations;
  j["force_at_evaluation_N"] = force_at_evaluation_N;
  j["memory_peak_MB"] = memory_peak_MB;
  j["mpi_ranks"] = mpi_ranks;
  j["degree"] = degree;
  j["refinement"] = refinement;
  j["slope_timoshenko_N_per_mm"] = slope_timoshenko_N_per_m * 1e-3;
  j["slope_euler_bernoulli_N_per_mm"] = slope_euler_bernoulli_N_per_m * 1e-3;
  if (gci) {
    j["gci"] = *gci;
    j["gci_percent"] = 100.0 * *gci;
  }
  return j;
}

}  // namespace straw::fem
