#include "compare/comparison/span_study.h"

#include "dem/run_estimate.h"
#include "fem_reference/run_estimate.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cases/src/bending.h"
#include "fem_reference/beam/beam_theory.h"

namespace straw::comparison {

namespace {
/// One span of the study: a straw of its own length, the same bonds and rig.
struct SpanMember {
  int units;
  dem::DemBendingCase dem;
  fem::TubeCase tube;
};
SpanMember span_member(const dem::DemBendingCase& dc0, const fem::TubeCase& tc0, double pitch_m, double ratio) {
  const double D = tc0.specimen.outer_diameter_m, c = tc0.rig.support_contact_length_m;
  const int units = static_cast<int>(std::lround((ratio * D + 2 * c) / pitch_m));
  const double length = units * pitch_m;
  fem::TubeCase tc = tc0;
  tc.specimen.length_m = length;
  tc.rig.span_m = length - 2 * c;
  return {units, dem::with_units(dc0, units), tc};  // equally quasi-static (see with_units)
}
}  // namespace

RunEstimate estimate_span_study(const dem::DemBendingCase& dc0, const fem::TubeCase& tc0,
                                const std::vector<double>& ratios, bool run_fem) {
  const double h = dem::bond_network_beam(dc0).pitch_m;
  RunEstimate total;
  for (double r : ratios) {
    const SpanMember m = span_member(dc0, tc0, h, r);
    total += dem::estimate_dem_run(m.dem);
    if (run_fem) total += fem::estimate_tube_run(m.tube);
  }
  total.what = "span study: " + std::to_string(ratios.size()) + " spans, DEM" + (run_fem ? " and FE" : "") +
               " each";
  return total;
}

namespace {

/// The study's table without its rows: what it shows and how it is plotted.
Study span_table() {
  Study s;
  s.name = "span";
  s.title = "Agreement over span (Eq. 6 on the centreline / section-averaged deflection)";
  s.description =
      "Bonds mapped once from the tube's E and Cowper k G A; each span is a straw of its own length. "
      "The discrete-chain column is the closed-form compliance of rigid units joined by springs "
      "(dem/straw/bond_beam_mapping.h): its gap to Timoshenko is the DEM's discreteness alone.";
  s.columns = {"L_over_D",          "span_mm",
               "units",             "E_dem_centreline_GPa",
               "E_fem_section_GPa", "E_timoshenko_GPa",
               "E_discrete_chain_GPa", "dem_vs_fem_rel",
               "fem_vs_timoshenko_rel", "shear_share_timoshenko"};
  s.x_column = 0;
  s.y_columns = {3, 4, 5, 6};
  s.x_label = "span / outer diameter";
  s.y_label = "Eq. 6 modulus (GPa)";
  return s;
}

/// One span's gated quantity, named by its L/D.
Quantity span_quantity(double L_over_D, int units, double E_dem, double E_fem, double E_timo, double E_chain,
                       double bending, double timoshenko, bool run_fem, double tolerance) {
  char name[64];
  std::snprintf(name, sizeof name, "span_LD_%.1f_E_eq6_centreline_GPa", L_over_D);
  Quantity q;
  q.name = name;
  q.dem = 1e-9 * E_dem;
  q.fem = 1e-9 * E_fem;
  q.beam = 1e-9 * E_timo;
  q.reference = run_fem ? "fem" : "beam";
  q.tolerance = tolerance;
  char why[200];
  std::snprintf(why, sizeof why,
                "span study: %d units; discrete chain predicts %.4f GPa; shear is %.1f %% of the "
                "Timoshenko compliance",
                units, 1e-9 * E_chain, 100 * (timoshenko - bending) / timoshenko);
  q.explanation = why;
  return q;
}

/// The widest DEM-FE gap, split: FE vs Timoshenko (the FE's own shear and local compliance),
/// discrete chain vs Timoshenko (rigid units), DEM vs discrete chain (contacts, dynamics).
std::string widest_gap_note(const Study& s) {
  std::size_t worst = 0;
  for (std::size_t i = 0; i < s.rows.size(); ++i)
    if (std::abs(s.rows[i][7]) > std::abs(s.rows[worst][7])) worst = i;
  const auto& w = s.rows[worst];
  char text[400];
  std::snprintf(text, sizeof text,
                "Span study: the DEM and FE part most at L/D = %.1f (%+.2f %%): the FE is %+.2f %% off "
                "Timoshenko, the discrete chain of %d rigid units %+.2f %% off Timoshenko, and the DEM run "
                "%+.2f %% off the discrete chain (contacts at nose and supports, residual dynamics).",
                w[0], 100 * w[7], 100 * w[8], static_cast<int>(w[2]), 100 * (w[6] / w[5] - 1), 100 * (w[3] / w[6] - 1));
  return text;
}

}  // namespace

SpanStudy run_span_study(const dem::DemBendingCase& dc0, const fem::TubeCase& tc0, const std::vector<double>& ratios,
                         bool run_fem, double tolerance, bool progress) {
  SpanStudy out;
  Study& s = out.table;
  s = span_table();
  const double D = tc0.specimen.outer_diameter_m;
  const double I = annulus_second_moment(D, tc0.specimen.wall_thickness_m);
  const beam::TubeSection section{D, tc0.specimen.wall_thickness_m};
  const beam::BeamMaterial material = {tc0.material.E_L_Pa, tc0.material.G_LT_Pa,
                                             tc0.material.nu_LT};  // as the mapping's Cowper k
  const dem::BeamRigidities network = dem::bond_network_beam(dc0);
  const double h = network.pitch_m;

  for (double r : ratios) {
    const SpanMember member = span_member(dc0, tc0, h, r);
    const int units = member.units;
    const double L = member.tube.rig.span_m;
    const dem::DemBendingCase& dc = member.dem;
    const fem::TubeCase& tc = member.tube;

    if (progress) std::fprintf(stderr, "span study: L/D = %.2f (%d units, L = %.2f mm)\n", L / D, units, 1e3 * L);
    const dem::DemBendingResult d = dem::run_dem_bending_test(dc);
    double E_fem = not_available, fem_vs_timo = not_available;
    if (run_fem) {
      const fem::TubeResult f = fem::run_tube_bending(tc);
      E_fem = f.E_eq6_beam_Pa;
      fem_vs_timo = f.slope_beam_N_per_m / f.slope_timoshenko_N_per_m - 1;
    }
    const double bending = beam::euler_bernoulli_compliance(L, section, material);
    const double timoshenko = beam::timoshenko_compliance(L, section, material);
    const double E_timo = modulus_eq6(1.0 / timoshenko, L, I);
    const double E_chain = modulus_eq6(network.discrete_chain_slope_N_per_m(L, units), L, I);
    const double E_dem = d.E_eq6_Pa;
    s.rows.push_back({L / D, 1e3 * L, static_cast<double>(units), 1e-9 * E_dem, 1e-9 * E_fem,
                      1e-9 * E_timo, 1e-9 * E_chain, run_fem ? E_dem / E_fem - 1 : not_available,
                      fem_vs_timo, (timoshenko - bending) / timoshenko});
    out.quantities.push_back(
        span_quantity(L / D, units, E_dem, E_fem, E_timo, E_chain, bending, timoshenko, run_fem, tolerance));
  }
  if (!s.rows.empty() && run_fem) out.note = widest_gap_note(s);
  return out;
}

}  // namespace straw::comparison
