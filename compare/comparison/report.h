// The HTML report of a comparison, built only from the result files in its folder, so it can be
// rebuilt (`straw report DIR`) without re-running any model:
//   DIR/comparison.json           quantities, gates, budgets, notes (written by `straw compare`)
//   DIR/dem/force_displacement.csv the DEM curve (columns named with units)
//   DIR/studies/*.json             optional studies: a table and a plot each (see Study)
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace straw::comparison {

/// A study (agreement over span, convergence, rate...) as written to DIR/studies/NAME.json.
struct Study {
  std::string name, title, description;
  std::vector<std::string> columns;           // with units
  std::vector<std::vector<double>> rows;
  // Plot: column indices of x and of each plotted y.
  int x_column = 0;
  std::vector<int> y_columns;
  bool log_x = false, log_y = false;
  std::string x_label, y_label;
  nlohmann::json summary = nlohmann::json::object();  // named results (keys carry units), shown under the table
  nlohmann::json to_json() const;
  static Study from_json(const nlohmann::json& j);
};
void write_study(const std::string& dir, const Study& s);

/// Build DIR/report.html from the files above; throws naming a missing or malformed file.
void write_comparison_report(const std::string& dir);

}  // namespace straw::comparison
