#include "fem_reference/tube_convergence.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cases/src/results.h"

namespace straw::fem {

static void estimate(TubeSequence& s) {
  if (s.runs.size() < 3) throw std::invalid_argument("a convergence sequence needs three runs");
  const std::size_t n = s.runs.size();
  std::vector<ConvergencePoint> beam, load;
  for (std::size_t i = n - 3; i < n; ++i) {
    beam.push_back({s.h[i], s.runs[i].slope_beam_N_per_m, s.runs[i].dofs, s.runs[i].wall_s});
    load.push_back({s.h[i], s.runs[i].slope_load_N_per_m, s.runs[i].dofs, s.runs[i].wall_s});
  }
  s.beam = richardson_three_grids(beam);
  s.load = richardson_three_grids(load);
}

double TubeSequence::gci() const { return std::max(beam.gci_fine, load.gci_fine); }

static nlohmann::json estimate_json(const RichardsonEstimate& e) {
  return {{"observed_order", e.observed_order},
          {"extrapolated_N_per_mm", e.extrapolated * 1e-3},
          {"gci_fine", e.gci_fine},
          {"gci_medium", e.gci_medium},
          {"asymptotic_ratio", e.asymptotic_ratio},
          {"oscillatory", e.oscillatory},
          {"note", e.note}};
}

nlohmann::json TubeSequence::to_json() const {
  nlohmann::json j;
  j["kind"] = kind;
  j["slope_beam"] = estimate_json(beam);
  j["slope_load"] = estimate_json(load);
  j["gci"] = gci();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    nlohmann::json r = runs[i].to_json();
    r["h_rel"] = h[i];
    j["runs"].push_back(r);
  }
  return j;
}

CsvTable TubeSequence::to_csv() const {
  CsvTable t;
  t.columns = {"refinement", "degree", "dofs", "h_rel", "slope_beam_N_per_mm",
               "slope_load_N_per_mm", "error_beam_rel", "error_load_rel", "wall_s"};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const TubeResult& r = runs[i];
    t.rows.push_back({double(r.refinement), double(r.degree), double(r.dofs), h[i],
                      r.slope_beam_N_per_m * 1e-3, r.slope_load_N_per_m * 1e-3,
                      std::abs(r.slope_beam_N_per_m / beam.extrapolated - 1.0),
                      std::abs(r.slope_load_N_per_m / load.extrapolated - 1.0), r.wall_s});
  }
  return t;
}

TubeSequence run_h_sequence(const TubeCase& c, const std::vector<unsigned>& levels,
                            const std::string& vtu_dir, bool verbose) {
  TubeSequence s;
  s.kind = "h";
  for (std::size_t i = 0; i < levels.size(); ++i) {
    TubeCase ci = c;
    ci.fem.refinement = levels[i];
    TubeOptions o;
    o.verbose = verbose;
    if (i + 1 == levels.size()) o.vtu_dir = vtu_dir;
    s.runs.push_back(run_tube_bending(ci, o));
    s.h.push_back(std::pow(0.5, levels[i]));
  }
  estimate(s);
  return s;
}

TubeSequence run_p_sequence(const TubeCase& c, const std::vector<unsigned>& degrees,
                            const std::string& vtu_dir, bool verbose) {
  TubeSequence s;
  s.kind = "p";
  for (std::size_t i = 0; i < degrees.size(); ++i) {
    TubeCase ci = c;
    ci.fem.degree = degrees[i];
    TubeOptions o;
    o.verbose = verbose;
    if (i + 1 == degrees.size()) o.vtu_dir = vtu_dir;
    s.runs.push_back(run_tube_bending(ci, o));
    s.h.push_back(h_from_dofs(s.runs.back().dofs) / h_from_dofs(s.runs.front().dofs));
  }
  estimate(s);
  return s;
}

}  // namespace straw::fem
