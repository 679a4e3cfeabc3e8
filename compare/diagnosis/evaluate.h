// Blind evaluation of the diagnosis on synthetic series with concealed mechanisms: fresh seeds
// and magnitudes per series, the confusion matrix of what was named against what was concealed.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/diagnosis/diagnose.h"

namespace straw::diagnosis {

struct EvaluationOptions {
  int per_class = 5;
  unsigned long seed0 = 100000;  // series k of class c uses seed0 + 1000 c + k
  int specimens = 4;
  double strength = 1;  // effect scale passed to the generator
  std::vector<std::string> classes;  // default: null + the catalogue
  std::string work_dir;              // where the series are written (and read back)
  DiagnoseOptions diagnose;
  bool progress = false;
  bool exhaustive = false;  // CLI: sets diagnose.prune_after_first_step = false
  // "shared": the generator of synth.h (the catalogue's forms); "engines": engine_synth.h (the
  // DEM straw and other forms; classes default to engine_truth_classes()).
  std::string truth = "shared";
  std::string dem_case;  // engines: the DEM straw
  // A series is labelled and scored by the physics named, `unexplained` aside (counted apart, in
  // EvaluationResult::with_unexplained); default for engines, whose forms are not the catalogue's
  // and leave structure in the residual; false: "a + unexplained" is "several" and wrong.
  bool unexplained_aside = false;
};

struct EvaluationResult {
  std::vector<std::string> classes;
  std::vector<std::string> labels;  // predicted: none, ids, unexplained, several
  std::vector<std::vector<int>> confusion;  // [class][label]
  std::vector<int> correct, total;
  int improvement_failures = 0;  // named something but the fit did not improve
  double worst_rmse_ratio = 0;   // largest rmse_after / rmse_before among named series
  int with_competing = 0;        // series where two physics fit within 10 in BIC
  int with_unexplained = 0;      // series with `unexplained` named beside a physics
  bool unexplained_aside = false;
  double seconds = 0;
  nlohmann::json series;         // one record per evaluated series
  std::string table() const;     // printable confusion matrix
  nlohmann::json to_json() const;
};

/// The label of a diagnosis: "none", the single id named, "unexplained" alone, or "several".
std::string diagnosis_label(const std::vector<std::string>& missing);

EvaluationResult evaluate(const EvaluationOptions& options);

}  // namespace straw::diagnosis
