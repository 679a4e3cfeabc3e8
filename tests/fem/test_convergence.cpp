// Richardson extrapolation and GCI (cases/src/convergence.h) on sequences with a known limit.
#include <gtest/gtest.h>

#include <cmath>

#include "cases/src/convergence.h"

using namespace straw;

TEST(Convergence, RecoversOrderAndLimitOfAPowerLaw) {
  for (double p : {1.0, 2.0, 4.0})
    for (double r : {2.0, 1.5}) {
      std::vector<ConvergencePoint> pts;
      for (int i = 0; i < 3; ++i) {
        const double h = std::pow(r, -i);
        pts.push_back({h, 3.0 + 0.2 * std::pow(h, p)});
      }
      const RichardsonEstimate e = richardson_three_grids(pts);
      EXPECT_NEAR(e.observed_order, p, 1e-8);
      EXPECT_NEAR(e.extrapolated, 3.0, 1e-10);
      // GCI = 1.25 |phi2 - phi1| / |phi1| / (r^p - 1)
      const double f1 = pts[2].value, f2 = pts[1].value;
      EXPECT_NEAR(e.gci_fine, 1.25 * std::abs(f2 - f1) / f1 / (std::pow(r, p) - 1), 1e-12);
      EXPECT_NEAR(e.asymptotic_ratio, 1.0, 1e-6);
      EXPECT_FALSE(e.oscillatory);
    }
}

TEST(Convergence, NonConstantRatio) {
  // Celik et al.'s iteration for r21 != r32.
  const std::vector<double> h = {1.0, 0.6, 0.25};
  std::vector<ConvergencePoint> pts;
  for (double hi : h) pts.push_back({hi, 1.0 - 0.5 * hi * hi * hi});
  const RichardsonEstimate e = richardson_three_grids(pts);
  EXPECT_NEAR(e.observed_order, 3.0, 1e-6);
  EXPECT_NEAR(e.extrapolated, 1.0, 1e-9);
}

TEST(Convergence, FlagsOscillation) {
  const RichardsonEstimate e =
      richardson_three_grids({{1.0, 1.1}, {0.5, 0.95}, {0.25, 1.01}});
  EXPECT_TRUE(e.oscillatory);
}

TEST(Convergence, RejectsRepeatedCellSizes) {
  EXPECT_THROW(richardson_three_grids({{1.0, 1.0}, {1.0, 1.1}, {0.5, 1.2}}),
               std::invalid_argument);
}

TEST(Convergence, ObservedOrdersFromErrors) {
  const auto o = observed_orders({{1.0, 1e-2}, {0.5, 1.25e-3}, {0.25, 1.5625e-4}});
  ASSERT_EQ(o.size(), 2u);
  EXPECT_NEAR(o[0], 3.0, 1e-12);
  EXPECT_NEAR(o[1], 3.0, 1e-12);
}
