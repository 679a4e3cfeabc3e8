// The agreement study over span: the same straw (bonds already mapped from the tube's E and G)
// and the same tube at several span / diameter ratios, DEM centreline against FE section average
// against Timoshenko, with the closed-form discrete-chain prediction that explains the DEM's
// discreteness.  Each span is its own straw: units = round((r D + 2 c) / h) rigid units of pitch
// h on supports of contact length c, so the span is units h - 2 c (close to, not exactly, r D).
#pragma once

#include "cases/src/run_budget.h"

#include <string>
#include <vector>

#include "compare/comparison/agreement.h"
#include "compare/comparison/report.h"
#include "dem/bending_run.h"
#include "fem_reference/tube_bending.h"

namespace straw::comparison {

struct SpanStudy {
  Study table;                       // DIR/studies/span.json
  std::vector<Quantity> quantities;  // E_eq6_centreline at each span (gated by the caller)
  std::string note;                  // where the DEM and FE part most, split into its causes
};

/// Runs DEM, FE (if run_fem) and Timoshenko at each ratio; `tolerance` gates every span's Eq. 6
/// centreline modulus (NaN: reported only).  Progress lines go to stderr when `progress`.
SpanStudy run_span_study(const dem::DemBendingCase& mapped_dem, const fem::TubeCase& tube,
                         const std::vector<double>& span_ratios, bool run_fem, double tolerance,
                         bool progress);

/// The study's runs, estimated before it starts (the guard rails, cases/src/run_budget.h).
RunEstimate estimate_span_study(const dem::DemBendingCase& mapped_dem, const fem::TubeCase& tube,
                                const std::vector<double>& span_ratios, bool run_fem);

}  // namespace straw::comparison
