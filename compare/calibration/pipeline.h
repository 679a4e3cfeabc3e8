// The paper's calibration route as commands: the Table 2 sweep and Fig. 5, the Box-Behnken sweep
// and its analysis (Tables 4 and 5), solving for a target, validation and uncertainty.
// Each step reads the case file, drives the model through the sweep engine (which stores every run
// under OUT/runs, so rerunning a step reuses them), computes its results without writing, and then
// hands them to the step's one writer (CSV, JSON, text, SVG/PNG under its output folder).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "compare/calibration/design.h"
#include "compare/calibration/sweep.h"

namespace straw::calibration {

struct PipelineOptions {
  std::string case_path;
  std::string out_dir;
  std::string model = "dem";  // dem | synthetic
  int jobs = 1;
  bool progress = true;
  bool force = false;  // run sweeps whose estimate exceeds the guard rails (cases/src/run_budget.h)
  Distribution distribution;
};

/// Table 2 design, 15 runs; writes sensitivity.csv, fig5{a,b,c}_*.csv and .svg.  Returns a summary.
nlohmann::json run_sensitivity(const PipelineOptions& o);

/// Table 3 design; writes table4.csv (actual units, readable by `straw anova`), table4_coded.csv,
/// anova.json, anova.txt.
nlohmann::json run_bbd(const PipelineOptions& o);

struct CalibrateOptions {
  std::optional<double> target_GPa, target_sd_GPa;  // default: the case file's
  std::string bbd_dir;                              // default: OUT/bbd
  bool validate = true;
  std::string route = "regression";  // regression (the paper's) | closed-form (the model's own, run_models.h)
};
/// BBD (reused if stored), fit, solution surface (CSV + SVG), picked point, validation runs (the
/// pick, the paper's point and the model's closed-form route if it has one: run_models.h), uncertainty;
/// writes calibration.json and calibration.txt.
nlohmann::json run_calibrate(const PipelineOptions& o, const CalibrateOptions& c);

/// The closed-form route alone (c.route == "closed-form"): no BBD; the model's route solves for the
/// target from the case's own bond parameters, one model run validates it.  Writes
/// calibration_closed_form.json; throws when the model has no route.
nlohmann::json run_calibrate_closed_form(const PipelineOptions& o, const CalibrateOptions& c);


}  // namespace straw::calibration
