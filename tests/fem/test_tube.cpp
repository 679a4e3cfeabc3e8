// The 3D FE tube (fem_reference/tube_bending.h) against exact and beam-theory solutions.  Coarse
// meshes (a few thousand unknowns, about a second per solve) keep this suite quick.
#include <gtest/gtest.h>

#include <cmath>

#include "cases/src/case_file.h"
#include "fem_reference/beam/beam_theory.h"
#include "cases/src/convergence.h"
#include "fem_reference/tube_bending.h"

using namespace straw;
using namespace straw::fem;

namespace {
std::string verification(const std::string& name) {
  return std::string(STRAW_SOURCE_DIR) + "/cases/verification/" + name;
}

TubeCase with_span(TubeCase c, double span) {
  c.rig.span_m = span;
  c.specimen.length_m = span + 10e-3;  // 5 mm overhangs, as in the paper
  return c;
}

double compliance_beam(const TubeCase& c) { return 1.0 / run_tube_bending(c).slope_beam_N_per_m; }

beam::TubeSection section(const TubeCase& c) { return {c.specimen.outer_diameter_m, c.specimen.wall_thickness_m}; }
beam::BeamMaterial beam_material(const TubeCase& c) {
  return beam::BeamMaterial::transversely_isotropic(c.material.E_L_Pa, c.material.G_LT_Pa, c.material.nu_LT);
}
}  // namespace

TEST(TubePureBending, ConvergesToTheExactSolutionAtTheOrderOfQ2) {
  const TubeCase base = load_tube_case(verification("fe_pure_bending.toml"));
  std::vector<ConvergencePoint> l2, h1;
  for (unsigned ref : {0u, 1u, 2u}) {
    TubeCase c = base;
    c.fem.refinement = ref;
    const PureBendingResult r = run_pure_bending(c);
    l2.push_back({r.h_rel, r.l2_error_rel, r.dofs});
    h1.push_back({r.h_rel, r.h1_error_rel, r.dofs});
    std::cout << "pure bending: refinement " << ref << ", " << r.dofs << " dofs: L2 error " << r.l2_error_rel
              << ", H1 error " << r.h1_error_rel << "\n";
  }
  // Q2 on a curved MappingQ2 mesh: L2 error O(h^3), H1 error O(h^2).
  const auto p_l2 = observed_orders(l2), p_h1 = observed_orders(h1);
  EXPECT_GT(p_l2.back(), 2.7);
  EXPECT_LT(p_l2.back(), 3.5);
  EXPECT_GT(p_h1.back(), 1.8);
  EXPECT_LT(p_h1.back(), 2.5);
  EXPECT_LT(l2.back().value, 1e-4);
}

TEST(TubeBending, SectionAveragedSlopeWithinHalfPercentOfTimoshenko) {
  const TubeCase base = load_tube_case(verification("fe_timoshenko.toml"));
  for (double span : {71e-3, 100e-3}) {  // span / D = 16.4 and 23
    const TubeCase c = with_span(base, span);
    const TubeResult r = run_tube_bending(c);
    const double t = 1.0 / beam::timoshenko_compliance(span, section(c), beam_material(c));
    std::cout << "span " << span * 1e3 << " mm: FE " << r.slope_beam_N_per_m * 1e-3 << " N/mm, Timoshenko " << t * 1e-3
              << " N/mm\n";
    EXPECT_NEAR(r.slope_beam_N_per_m / t, 1.0, 5e-3) << "span " << span;
    // What an indenter measures includes the wall's local flattening: softer than the beam.
    EXPECT_LT(r.slope_load_N_per_m, r.slope_beam_N_per_m);
  }
}

TEST(TubeBending, EulerBernoulliGapShrinksAtTheShearRate) {
  // Shear theory: C / C_EB - 1 = 12 E I / (k G A L^2), so the gap falls as L^-2.
  const TubeCase base = load_tube_case(verification("fe_timoshenko.toml"));
  std::vector<ConvergencePoint> gaps;
  for (double span : {40e-3, 71e-3, 100e-3}) {
    const TubeCase c = with_span(base, span);
    const double eb = beam::euler_bernoulli_compliance(span, section(c), beam_material(c));
    const double gap = compliance_beam(c) / eb - 1.0;
    const double shear = beam::timoshenko_compliance(span, section(c), beam_material(c)) / eb - 1;
    std::cout << "span " << span * 1e3 << " mm: FE gap " << gap << ", Timoshenko " << shear << "\n";
    ASSERT_GT(gap, 0.0);
    gaps.push_back({span, gap});
  }
  for (double rate : observed_orders(gaps)) EXPECT_NEAR(rate, -2.0, 0.15);
}

TEST(TubeBending, TransverseIsotropyShowsTimoshenkoShearCompliance) {
  // G_LT ten times lower than isotropic.  The added compliance per unit span (the difference of
  // two spans removes the span-independent local terms at the load and the supports) is the shear
  // term L / (4 k G A) of Timoshenko, k from Cowper with the flexural Poisson ratio (beam_theory.h).
  const TubeCase soft = load_tube_case(verification("fe_transverse.toml"));
  TubeCase stiff = soft;
  stiff.material.G_LT_Pa *= 10.0;
  const double L1 = 71e-3, L2 = 100e-3;
  auto added = [&](double L) { return compliance_beam(with_span(soft, L)) - compliance_beam(with_span(stiff, L)); };
  auto added_t = [&](double L) {
    return beam::timoshenko_compliance(L, section(soft), beam_material(soft)) -
           beam::timoshenko_compliance(L, section(stiff), beam_material(stiff));
  };
  const double a1 = added(L1), a2 = added(L2);
  const double per_length_fe = (a2 - a1) / (L2 - L1);
  const double per_length_t = (added_t(L2) - added_t(L1)) / (L2 - L1);
  std::cout << "added shear compliance at " << L1 * 1e3 << " mm: FE " << a1 << " m/N, Timoshenko " << added_t(L1)
            << " m/N; per unit span: FE " << per_length_fe << ", Timoshenko " << per_length_t << " 1/(N)\n";
  EXPECT_NEAR(per_length_fe / per_length_t, 1.0, 0.02);
  // At the paper's span the local terms still leave it within a few percent.
  EXPECT_NEAR(a1 / added_t(L1), 1.0, 0.05);
}

TEST(TubeAssembly, ScalarBlocksGiveStep8sStiffness) {
  // The element stiffness summed by scalar gradient blocks (the default) against step-8's loop
  // over the vector shape functions' strains, on a transversely isotropic tube (every
  // C_{c k c' l} pairing distinct; E_T != E_L, nu_TT != nu_LT), at Q2 on a coarse mesh.
  TubeCase c = load_tube_case(verification("fe_transverse.toml"));
  c.material.E_T_Pa = 0.5 * c.material.E_L_Pa;
  c.material.nu_TT = 0.3;
  c.fem.degree = 2;
  c.fem.cells_around = 8;
  c.fem.axial_cell_m = 5e-3;
  c.fem.assembly = AssemblyKind::vector_shapes;
  const TubeResult step8 = run_tube_bending(c);
  c.fem.assembly = AssemblyKind::scalar_blocks;
  const TubeResult blocks = run_tube_bending(c);
  std::cout << "slopes (N/m): step-8 " << step8.slope_beam_N_per_m << " / " << step8.slope_load_N_per_m
            << ", scalar blocks " << blocks.slope_beam_N_per_m << " / " << blocks.slope_load_N_per_m << "\n";
  // Rounding of the element sums, amplified by the thin wall's conditioning (~1e-10 observed).
  EXPECT_NEAR(blocks.slope_beam_N_per_m / step8.slope_beam_N_per_m, 1.0, 1e-8);
  EXPECT_NEAR(blocks.slope_load_N_per_m / step8.slope_load_N_per_m, 1.0, 1e-8);
}

TEST(TubeCaseFile, ErrorsNameFileLineAndKey) {
  const std::string text = R"(
[specimen]
outer_diameter_mm = 4.34
wall_thickness_mm = 0.42
length_mm = 81.0
mass_per_length_kg_per_m = 1.67e-3
[rig]
span_mm = 71.0
support_contact_length_mm = 5.0
indenter_diameter_mm = 8.0
speed_mm_per_min = 10.0
[material]
E_GPa = 1.9363
nu = 0.4
[fem]
cells_around = 18
)";
  try {
    read_tube_case(CaseFile::parse(text, "bad.toml")->root());
    FAIL() << "cells_around = 18 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 16);
    EXPECT_NE(std::string(e.what()).find("[fem] cells_around"), std::string::npos) << e.what();
  }
  std::string typo = text;
  typo.replace(typo.find("cells_around = 18"), 17, "cells_arund = 16");
  EXPECT_THROW(read_tube_case(CaseFile::parse(typo, "typo.toml")->root()), InputError);
  std::string ti = text;
  ti.replace(ti.find("E_GPa = 1.9363\nnu = 0.4"), 23,
             "model = \"transversely_isotropic\"\nE_L_GPa = 1\nE_T_GPa = 1\nG_LT_GPa = 0.1\n"
             "nu_LT = 0.9\nnu_TT = 0.4");
  EXPECT_THROW(read_tube_case(CaseFile::parse(ti, "ti.toml")->root()), InputError);
}

TEST(TubeBending, ContactWithTheIndenterKeepsTheBeamSlope) {
  // The rigid 8 mm indenter (active set) instead of the traction patch: the section-averaged
  // slope is a beam quantity and hardly changes; the load-line slope includes the contact zone.
  const TubeCase c = load_tube_case(verification("fe_contact.toml"));
  TubeCase t = c;
  t.fem.load = LoadModel::traction;
  const TubeResult rc = run_tube_bending(c), rt = run_tube_bending(t);
  std::cout << "contact: " << rc.active_set_iterations << " active-set iterations, F " << rc.force_at_evaluation_N
            << " N at 0.3 mm, slope_beam " << rc.slope_beam_N_per_m << " (traction " << rt.slope_beam_N_per_m
            << "), slope_load " << rc.slope_load_N_per_m << " (traction " << rt.slope_load_N_per_m << ") N/m\n";
  EXPECT_GT(rc.active_set_iterations, 1u);
  EXPECT_NEAR(rc.slope_beam_N_per_m / rt.slope_beam_N_per_m, 1.0, 0.01);
  EXPECT_LT(rc.slope_load_N_per_m, rc.slope_beam_N_per_m);
}
