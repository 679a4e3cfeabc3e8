// Convergence studies of the FE tube: an h-sequence (global refinements) and a p-sequence
// (element degrees) of run_tube_bending, with the observed order, Richardson extrapolation and
// Roache's GCI of both slopes from the three finest solutions (convergence.h).  No deal.II here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cases/src/convergence.h"
#include "fem_reference/tube_bending.h"
#include "cases/src/results.h"

namespace straw::fem {

struct TubeSequence {
  std::string kind;  // "h" or "p"
  std::vector<TubeResult> runs;  // coarse to fine
  std::vector<double> h;         // representative cell size of each run (h: 2^-refinement, p: N^-1/3)
  RichardsonEstimate beam, load;  // of slope_beam and slope_load
  /// The larger of the two fine-grid GCIs (relative).
  double gci() const;
  nlohmann::json to_json() const;
  CsvTable to_csv() const;
};

/// Run `c` at each refinement level (h) or element degree (p), everything else as in the case.
/// `vtu_dir` (if not empty) receives the finest solution.
TubeSequence run_h_sequence(const TubeCase& c, const std::vector<unsigned>& refinements,
                            const std::string& vtu_dir = "", bool verbose = false);
TubeSequence run_p_sequence(const TubeCase& c, const std::vector<unsigned>& degrees,
                            const std::string& vtu_dir = "", bool verbose = false);

}  // namespace straw::fem
