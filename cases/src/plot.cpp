#include "cases/src/plot.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "cases/src/results.h"

namespace straw {

namespace {

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string script(const Plot& p, const std::string& terminal, const std::string& output) {
  std::ostringstream s;
  s.precision(12);
  s << "set terminal " << terminal << " size " << p.width_px << "," << p.height_px << "\n";
  s << "set output " << quote(output) << "\n";
  s << "set title " << quote(p.title) << " noenhanced\n";
  s << "set xlabel " << quote(p.x_label) << " noenhanced\n";
  s << "set ylabel " << quote(p.y_label) << " noenhanced\n";
  s << "set grid\n" << (p.key_outside ? "set key outside right top noenhanced\n" : "set key top left noenhanced\n");
  for (const auto& m : p.markers) {
    if (m.band)
      s << "set object rect from " << m.from << ", graph 0 to " << m.to
        << ", graph 1 behind fillcolor rgb '#e8eef8' fillstyle solid 1.0 noborder\n";
    else
      s << "set arrow from " << m.from << ", graph 0 to " << m.from
        << ", graph 1 nohead dashtype 3 lw 1.5 lc rgb '#555555'\n";
    if (!m.label.empty())
      s << "set label " << quote(m.label) << " at " << (m.band ? 0.5 * (m.from + m.to) : m.from)
        << ", graph 0.96 center front noenhanced font ',10'\n";
  }
  if (p.log_x) s << "set logscale x\n";
  if (p.log_y) s << "set logscale y\n";
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    const auto& ser = p.series[i];
    if (ser.x.size() != ser.y.size() || (!ser.y_error.empty() && ser.y_error.size() != ser.y.size()))
      throw std::invalid_argument("plot '" + p.title + "': series '" + ser.label +
                                  "' has columns of different lengths");
    s << "$D" << i << " << EOD\n";
    for (std::size_t k = 0; k < ser.x.size(); ++k) {
      if (!std::isfinite(ser.x[k]) || !std::isfinite(ser.y[k])) {
        s << "\n";  // a gap, never a made-up point
        continue;
      }
      s << ser.x[k] << " " << ser.y[k];
      if (!ser.y_error.empty()) s << " " << ser.y_error[k];
      s << "\n";
    }
    s << "EOD\n";
  }
  s << "plot ";
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    const auto& ser = p.series[i];
    s << (i ? ", " : "") << "$D" << i << " using 1:2" << (ser.y_error.empty() ? "" : ":3")
      << " with " << (ser.y_error.empty() ? ser.style : "yerrorbars") << " lw 2";
    if (!ser.colour.empty()) s << " lc rgb " << quote(ser.colour);
    if (ser.dash > 0) s << " dashtype " << ser.dash;
    s << " title " << quote(ser.label);
  }
  if (p.series.empty()) s << "NaN notitle";
  s << "\nunset output\n";
  return s.str();
}

std::string run_gnuplot(const Plot& p, const std::string& terminal, const std::string& suffix) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path();
  const std::string stem = "straw_plot_" + std::to_string(::getpid()) + "_" +
                           std::to_string(reinterpret_cast<std::uintptr_t>(&p));
  const fs::path gp = dir / (stem + ".gp"), out = dir / (stem + suffix), err = dir / (stem + ".err");
  {
    std::ofstream f(gp);
    f << script(p, terminal, out.string());
  }
  const std::string cmd = "gnuplot " + quote(gp.string()) + " 2> " + quote(err.string());
  const int rc = std::system(cmd.c_str());
  std::ifstream o(out, std::ios::binary);
  std::ostringstream text;
  text << o.rdbuf();
  std::ifstream e(err);
  std::ostringstream errtext;
  errtext << e.rdbuf();
  std::error_code ec;
  fs::remove(gp, ec);
  fs::remove(out, ec);
  fs::remove(err, ec);
  if (rc != 0 || text.str().empty())
    throw std::runtime_error("gnuplot failed for plot '" + p.title + "': " + errtext.str() +
                             " (is gnuplot-nox installed? .ci/setup installs it)");
  return text.str();
}

}  // namespace

std::string render_svg(const Plot& p) {
  return run_gnuplot(p, "svg dynamic enhanced font 'Helvetica,12' background rgb 'white'", ".svg");
}

void write_plot(const std::string& path, const Plot& p) {
  const bool png = path.size() > 4 && path.substr(path.size() - 4) == ".png";
  write_file_atomic(path, png ? run_gnuplot(p, "pngcairo", ".png") : render_svg(p));
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace straw
