// Plots for reports, drawn by gnuplot (Debian's gnuplot-nox) as SVG from data we pass it.
// Reports embed the SVG text, so an HTML report is one self-contained file; the same Plot can be
// written as a .svg (or .png) next to the CSV it was drawn from, so plots rebuild from results.
#pragma once

#include <string>
#include <vector>

namespace straw {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  std::string style = "lines";  // gnuplot style: lines, points, linespoints
  std::vector<double> y_error;  // optional error bars (style becomes yerrorbars)
};

struct Plot {
  std::string title;
  std::string x_label, y_label;  // with units: "deflection (mm)"
  bool log_x = false, log_y = false;
  int width_px = 640, height_px = 420;
  std::vector<PlotSeries> series;
};

/// Render with gnuplot and return the SVG text.  Throws with gnuplot's message on failure.
std::string render_svg(const Plot& plot);
/// Write `path` (.svg or .png, by extension) atomically.
void write_plot(const std::string& path, const Plot& plot);

/// Escape text for HTML.
std::string html_escape(const std::string& s);

}  // namespace straw
