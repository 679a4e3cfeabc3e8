// Blind evaluation: for null data and each mechanism, series with fresh seeds and magnitudes; the
// confusion matrix is printed.  Targets (issue 6): >= 90 % correct naming per mechanism, <= 5 %
// false alarms on null data, and a fit improvement whenever something is named.  The seeds are
// not those the thresholds were calibrated on (README: calibration).  STRAW_BLIND_PER_CLASS
// overrides the number of series per class (default 4: about two minutes on two busy cores).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "compare/diagnosis/evaluate.h"

using namespace straw::diagnosis;

TEST(BlindEvaluation, ConcealedMechanismsAreNamed) {
  EvaluationOptions o;
  o.per_class = 4;
  if (const char* n = std::getenv("STRAW_BLIND_PER_CLASS")) o.per_class = std::atoi(n);
  o.seed0 = 900000;
  o.specimens = 4;
  const EvaluationResult r = evaluate(o);
  std::cout << r.table() << "time " << r.seconds << " s\n";
  for (std::size_t c = 0; c < r.classes.size(); ++c) {
    const double rate = static_cast<double>(r.correct[c]) / r.total[c];
    if (r.classes[c] == "null")
      EXPECT_GE(rate, 0.95) << "false alarms on null data: " << r.total[c] - r.correct[c] << "/" << r.total[c];
    else
      EXPECT_GE(rate, 0.9) << r.classes[c] << ": " << r.correct[c] << "/" << r.total[c];
  }
  EXPECT_EQ(r.improvement_failures, 0);
  EXPECT_LT(r.worst_rmse_ratio, 1.0);
}
