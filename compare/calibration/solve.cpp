#include "compare/calibration/solve.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_poly.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace straw::calibration {

namespace {
// Along one factor the model is a quadratic a2 u^2 + a1 u + a0 (Eq. 9); read its coefficients off
// three evaluations.
struct Quadratic {
  double a2, a1, a0;
};
Quadratic along(const ResponseSurfaceFit& fit, Eigen::VectorXd x, int f, double yt) {
  x(f) = 0;
  const double f0 = fit.predict_transformed_coded(x) - yt;
  x(f) = 1;
  const double fp = fit.predict_transformed_coded(x) - yt;
  x(f) = -1;
  const double fm = fit.predict_transformed_coded(x) - yt;
  return {0.5 * (fp + fm) - f0, 0.5 * (fp - fm), f0};
}

std::vector<double> roots_transformed(const ResponseSurfaceFit& fit, const Eigen::VectorXd& at, int f, double yt) {
  const Quadratic q = along(fit, at, f, yt);
  double r0 = 0, r1 = 0;
  const double scale = std::fabs(q.a0) + std::fabs(q.a1) + std::fabs(q.a2);
  std::vector<double> out;
  int n = 0;
  if (std::fabs(q.a2) <= 1e-14 * scale) {
    if (std::fabs(q.a1) <= 1e-14 * scale) return out;
    r0 = -q.a0 / q.a1;
    n = 1;
  } else {
    n = gsl_poly_solve_quadratic(q.a2, q.a1, q.a0, &r0, &r1);
  }
  if (n >= 1 && r0 >= -1 - 1e-12 && r0 <= 1 + 1e-12) out.push_back(std::clamp(r0, -1.0, 1.0));
  if (n == 2 && r1 != r0 && r1 >= -1 - 1e-12 && r1 <= 1 + 1e-12) out.push_back(std::clamp(r1, -1.0, 1.0));
  return out;
}

double transformed_target(const ResponseSurfaceFit& fit, double target) {
  if (!fit.transform.defined_at(target))
    throw std::invalid_argument("target " + std::to_string(target) + " is outside the domain of " +
                                fit.transform.describe(fit.response_name));
  return fit.transform.apply(target);
}
}  // namespace

std::vector<double> roots_along(const ResponseSurfaceFit& fit, const Eigen::VectorXd& at, int f, double target) {
  return roots_transformed(fit, at, f, transformed_target(fit, target));
}

std::vector<SolutionPoint> sample_solution_surface(const ResponseSurfaceFit& fit, double target, int samples,
                                                   int solved_for) {
  const int k = static_cast<int>(fit.factors.size());
  if (solved_for < 0 || solved_for >= k) throw std::invalid_argument("sample_solution_surface: bad factor");
  if (samples < 2) throw std::invalid_argument("sample_solution_surface: need at least 2 samples per axis");
  const double yt = transformed_target(fit, target);
  std::vector<int> free;
  for (int f = 0; f < k; ++f)
    if (f != solved_for) free.push_back(f);
  std::vector<SolutionPoint> out;
  std::vector<int> idx(free.size(), 0);
  while (true) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(k);
    for (std::size_t d = 0; d < free.size(); ++d) x(free[d]) = -1.0 + 2.0 * idx[d] / (samples - 1);
    const auto r = roots_transformed(fit, x, solved_for, yt);
    for (std::size_t b = 0; b < r.size(); ++b) {
      SolutionPoint p;
      p.coded = x;
      p.coded(solved_for) = r[b];
      p.solved_for = solved_for;
      p.branch = static_cast<int>(b);
      out.push_back(p);
    }
    std::size_t d = 0;
    while (d < idx.size() && ++idx[d] == samples) idx[d++] = 0;
    if (d == idx.size()) break;
  }
  return out;
}

namespace {
struct RefineData {
  const ResponseSurfaceFit* fit;
  double yt;
  int solved_for;
  std::vector<int> free;
  Eigen::VectorXd reference;  // coded
  double start_root;
};
// Objective of the refinement: distance to the reference of the solution reached by solving for
// `solved_for` at the free coordinates v; points leaving the box or losing the root are penalised.
double refine_objective(const gsl_vector* v, void* p) {
  auto* d = static_cast<RefineData*>(p);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d->fit->factors.size());
  for (std::size_t i = 0; i < d->free.size(); ++i) {
    const double u = gsl_vector_get(v, i);
    if (u < -1 || u > 1) return 1e6 + std::fabs(u);
    x(d->free[i]) = u;
  }
  const auto r = roots_transformed(*d->fit, x, d->solved_for, d->yt);
  if (r.empty()) return 1e6;
  double best = r[0];
  for (double c : r)
    if (std::fabs(c - d->start_root) < std::fabs(best - d->start_root)) best = c;
  x(d->solved_for) = best;
  return (x - d->reference).squaredNorm();
}
}  // namespace

PickedSolution pick_solution(const ResponseSurfaceFit& fit, double target, const std::string& rule,
                             const Eigen::VectorXd& reference_actual, int samples) {
  const int k = static_cast<int>(fit.factors.size());
  Eigen::VectorXd ref = Eigen::VectorXd::Zero(k);
  if (rule == "nearest-paper") ref = fit.coded_of(reference_actual);
  else if (rule != "nearest-centre") throw std::invalid_argument("unknown pick rule '" + rule + "'");
  const double yt = transformed_target(fit, target);

  // Best sample over every parametrisation, then a Nelder-Mead refinement (GSL) on its chart.
  double best = std::numeric_limits<double>::infinity();
  SolutionPoint best_point;
  for (int f = 0; f < k; ++f)
    for (const auto& p : sample_solution_surface(fit, target, samples, f)) {
      const double dist = (p.coded - ref).squaredNorm();
      if (dist < best) {
        best = dist;
        best_point = p;
      }
    }
  if (!std::isfinite(best))
    throw std::runtime_error("no point of the design box reaches the target " + std::to_string(target) + " " +
                             fit.response_name + " on the fitted surface (the target is outside the range the "
                             "design explored)");
  RefineData d{&fit, yt, best_point.solved_for, {}, ref, best_point.coded(best_point.solved_for)};
  for (int f = 0; f < k; ++f)
    if (f != best_point.solved_for) d.free.push_back(f);
  Eigen::VectorXd x = best_point.coded;
  if (!d.free.empty()) {
    const std::size_t m = d.free.size();
    gsl_multimin_function F{refine_objective, m, &d};
    gsl_vector* v = gsl_vector_alloc(m);
    gsl_vector* step = gsl_vector_alloc(m);
    for (std::size_t i = 0; i < m; ++i) {
      gsl_vector_set(v, i, x(d.free[i]));
      gsl_vector_set(step, i, 0.05);
    }
    gsl_multimin_fminimizer* s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, m);
    gsl_multimin_fminimizer_set(s, &F, v, step);
    for (int it = 0; it < 2000; ++it) {
      if (gsl_multimin_fminimizer_iterate(s)) break;
      if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), 1e-10) == GSL_SUCCESS) break;
    }
    if (gsl_multimin_fminimizer_minimum(s) <= best) {
      Eigen::VectorXd y = Eigen::VectorXd::Zero(k);
      for (std::size_t i = 0; i < m; ++i) y(d.free[i]) = gsl_vector_get(s->x, i);
      const auto r = roots_transformed(fit, y, d.solved_for, yt);
      if (!r.empty()) {
        double c = r[0];
        for (double t : r)
          if (std::fabs(t - d.start_root) < std::fabs(c - d.start_root)) c = t;
        y(d.solved_for) = c;
        x = y;
      }
    }
    gsl_multimin_fminimizer_free(s);
    gsl_vector_free(v);
    gsl_vector_free(step);
  }
  PickedSolution out;
  out.rule = rule;
  out.coded = x;
  out.actual.resize(k);
  for (int f = 0; f < k; ++f) out.actual(f) = fit.factors[f].actual(x(f));
  const double yhat = fit.predict_transformed_coded(x);
  out.predicted = fit.transform.inverse(yhat);
  if (auto se = fit.prediction_se_coded(x)) {
    const double t = gsl_cdf_tdist_Pinv(0.975, fit.df_residual);
    out.predicted_ci_low = fit.transform.inverse(yhat - t * *se);
    out.predicted_ci_high = fit.transform.inverse(yhat + t * *se);
  }
  return out;
}

std::optional<std::pair<double, double>> factor_interval(const ResponseSurfaceFit& fit, const Eigen::VectorXd& at,
                                                         int f, double lo, double hi) {
  // {u in [-1,1] : lo <= y(u) <= hi} for a quadratic y may be two pieces: report the connected
  // piece that contains the calibrated point at(f).  Between consecutive crossings of lo or hi the
  // membership is constant, so walk outwards piece by piece.
  auto inside = [&](double u) {
    Eigen::VectorXd x = at;
    x(f) = u;
    const double y = fit.transform.inverse(fit.predict_transformed_coded(x));
    return y >= lo && y <= hi;
  };
  const double u0 = at(f);
  if (!inside(u0)) return std::nullopt;
  std::vector<double> cuts = {-1.0, 1.0, u0};
  for (double t : {lo, hi})
    if (fit.transform.defined_at(t))
      for (double r : roots_along(fit, at, f, t)) cuts.push_back(r);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  const auto i0 = std::find(cuts.begin(), cuts.end(), u0) - cuts.begin();
  auto lower = i0, upper = i0;
  while (lower > 0 && inside(0.5 * (cuts[lower - 1] + cuts[lower]))) --lower;
  while (upper + 1 < static_cast<long>(cuts.size()) && inside(0.5 * (cuts[upper] + cuts[upper + 1]))) ++upper;
  return std::make_pair(cuts[lower], cuts[upper]);
}

}  // namespace straw::calibration
