#include "cases/src/convergence.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace straw {

double h_from_dofs(unsigned long dofs) {
  if (dofs == 0) throw std::invalid_argument("h_from_dofs: zero unknowns");
  return std::cbrt(1.0 / static_cast<double>(dofs));
}

static void sort_coarse_to_fine(std::vector<ConvergencePoint>& p) {
  std::sort(p.begin(), p.end(),
            [](const ConvergencePoint& a, const ConvergencePoint& b) { return a.h > b.h; });
}

RichardsonEstimate richardson_three_grids(std::vector<ConvergencePoint> points, double Fs) {
  if (points.size() != 3)
    throw std::invalid_argument("richardson_three_grids: need exactly three solutions");
  sort_coarse_to_fine(points);
  const ConvergencePoint& c3 = points[0];  // coarse (Celik's index 3)
  const ConvergencePoint& c2 = points[1];
  const ConvergencePoint& c1 = points[2];  // fine
  if (!(c3.h > c2.h && c2.h > c1.h))
    throw std::invalid_argument("richardson_three_grids: the three cell sizes must differ");
  const double r21 = c2.h / c1.h, r32 = c3.h / c2.h;
  const double e21 = c2.value - c1.value, e32 = c3.value - c2.value;
  RichardsonEstimate out;
  const double scale = std::max(std::abs(c1.value), 1e-300);
  if (std::abs(e21) <= 1e-14 * scale) {
    out.converged_exactly = true;
    out.extrapolated = c1.value;
    out.note = "the two finest solutions agree to round-off";
    return out;
  }
  const double s = (e32 / e21) >= 0 ? 1.0 : -1.0;
  out.oscillatory = s < 0;
  // Celik et al. (2008) Eq. 3: p = |ln|e32/e21| + q(p)| / ln r21, q = ln((r21^p - s)/(r32^p - s)).
  double p = std::abs(std::log(std::abs(e32 / e21))) / std::log(r21);
  for (int it = 0; it < 200; ++it) {
    const double q = std::log((std::pow(r21, p) - s) / (std::pow(r32, p) - s));
    const double pn = std::abs(std::log(std::abs(e32 / e21)) + q) / std::log(r21);
    if (!std::isfinite(pn)) break;
    if (std::abs(pn - p) < 1e-12 * std::max(1.0, p)) {
      p = pn;
      break;
    }
    p = pn;
  }
  out.observed_order = p;
  const double r21p = std::pow(r21, p);
  out.extrapolated = (r21p * c1.value - c2.value) / (r21p - 1.0);  // Celik Eq. 4
  const double ea21 = std::abs(e21 / c1.value);
  const double ea32 = std::abs(e32 / c2.value);
  out.gci_fine = Fs * ea21 / (r21p - 1.0);  // Celik Eq. 5 (Roache's GCI)
  out.gci_medium = Fs * ea32 / (std::pow(r32, p) - 1.0);
  out.asymptotic_ratio = out.gci_medium / (r21p * out.gci_fine) *
                         (std::abs(c2.value) / std::abs(c1.value));
  if (out.oscillatory) out.note = "oscillatory convergence: GCI is indicative only";
  return out;
}

std::vector<double> observed_orders(std::vector<ConvergencePoint> p) {
  sort_coarse_to_fine(p);
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    out.push_back(std::log(std::abs(p[i].value) / std::abs(p[i + 1].value)) /
                  std::log(p[i].h / p[i + 1].h));
  return out;
}

}  // namespace straw
