#include "cases/src/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace straw {

namespace {
std::string seconds(double s) {
  char b[32];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.1f s", s);
  else
    std::snprintf(b, sizeof b, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(std::fmod(s, 60.0)));
  return b;
}
}  // namespace

Progress::Progress(std::string stage, bool enabled, const std::string& what)
    : stage_(std::move(stage)),
      enabled_(enabled),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  if (enabled_) std::fprintf(stderr, "== %s%s\n", stage_.c_str(), what.empty() ? "" : (": " + what).c_str());
}

std::string Progress::line(const std::string& stage, double fraction, double elapsed_s, const std::string& detail) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  std::string eta = "ETA -";
  if (f > 1e-3) eta = "ETA " + seconds(elapsed_s * (1.0 - f) / f);
  char b[64];
  std::snprintf(b, sizeof b, "%3.0f %%", 100.0 * f);
  return "   " + stage + "  " + b + "  elapsed " + seconds(elapsed_s) + "  " + eta +
         (detail.empty() ? "" : "  " + detail);
}

void Progress::update(double fraction, const std::string& detail) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < 1.0) return;
  last_ = now;
  const std::string l = line(stage_, fraction, std::chrono::duration<double>(now - start_).count(), detail);
  if (terminal_) {
    std::fprintf(stderr, "\r%s\033[K", l.c_str());
    open_line_ = true;
  } else {
    std::fprintf(stderr, "%s\n", l.c_str());
  }
}

void Progress::done(const std::string& detail) {
  if (!enabled_ || finished_) return;
  finished_ = true;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s   %s: done in %s%s\n", open_line_ ? "\r\033[K" : "", stage_.c_str(), seconds(s).c_str(),
               detail.empty() ? "" : (" (" + detail + ")").c_str());
}

Progress::~Progress() { done(); }

}  // namespace straw
