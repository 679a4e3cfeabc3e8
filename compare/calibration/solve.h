// Solving the fitted response surface for a target modulus (section 3.3).  With one target and
// three factors the solutions form a surface in the design box; it is sampled, one point is picked
// by a documented rule, and the target's scatter is propagated into parameter ranges.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compare/calibration/response_surface.h"

namespace straw::calibration {

/// Points of {x in [-1,1]^k : prediction(x) = target}, found by fixing all factors but `solved_for`
/// on a grid and solving the quadratic in the remaining one (GSL).
struct SolutionPoint {
  Eigen::VectorXd coded;
  int solved_for = 0;
  int branch = 0;  // 0: smaller root, 1: larger root of the quadratic in the solved factor
};
std::vector<SolutionPoint> sample_solution_surface(const ResponseSurfaceFit& fit, double target, int samples,
                                                   int solved_for);

/// Rules for picking one solution:
///   nearest-centre  the solution closest to the design centre in coded units (where the
///                   regression's prediction variance is smallest for a rotatable-like design,
///                   and no factor is pushed to the edge of the box);
///   nearest-paper   the solution closest (coded units) to the paper's calibrated point.
struct PickedSolution {
  Eigen::VectorXd coded, actual;
  double predicted = 0;  // back-transformed prediction (should equal the target)
  std::optional<double> predicted_ci_low, predicted_ci_high;  // 95 % CI of the mean prediction
  std::string rule;
};
PickedSolution pick_solution(const ResponseSurfaceFit& fit, double target, const std::string& rule,
                             const Eigen::VectorXd& reference_actual, int samples);

/// With the other factors fixed at `at` (coded), the interval of factor f (coded, within [-1,1])
/// whose predictions lie in [lo, hi]; empty when none.
std::optional<std::pair<double, double>> factor_interval(const ResponseSurfaceFit& fit, const Eigen::VectorXd& at,
                                                         int f, double lo, double hi);

/// Roots in [-1,1] of prediction = target along factor f with the others at `at` (coded).
std::vector<double> roots_along(const ResponseSurfaceFit& fit, const Eigen::VectorXd& at, int f, double target);

}  // namespace straw::calibration
