// Reading and writing design tables: one row per run, factor columns in actual units (names carry
// units: R_b_mm, k_nb_N_per_m3) and one response column (E_GPa).  Every reading error names the
// file, the line and the column.
#pragma once

#include <string>

#include "compare/calibration/response_surface.h"

namespace straw::calibration {

/// Read a CSV design table.  Lines starting with '#' and blank lines are comments.  The first other
/// line is the header.  A column named `run` (or `No`) holds run labels; the response is the column
/// `response` (default: the last one); every other column is a factor.
DesignTable read_design_table(const std::string& path, const std::string& response = "");
DesignTable parse_design_table(const std::string& text, const std::string& name, const std::string& response = "");

/// CSV text of a design table (run, factors..., response), full precision.
std::string design_table_csv(const DesignTable& table, const std::string& comment = "");

}  // namespace straw::calibration
