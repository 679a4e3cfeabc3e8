// Closed-form beam theory and the 1D Timoshenko beam FE (fem_reference/beam).
#include <gtest/gtest.h>

#include <cmath>

#include "fem_reference/beam/beam_theory.h"
#include "fem_reference/beam/timoshenko_fe.h"

using namespace straw::beam;

namespace {
const TubeSection paper{4.34e-3, 0.42e-3};
const BeamMaterial iso = BeamMaterial::isotropic(1.9363e9, 0.4);

TimoshenkoBeam beam_of(double L, double a, const BeamMaterial& m) {
  return {L, a, m.axial_modulus_Pa * paper.second_moment(),
          cowper_shear_coefficient(paper, m.poisson_ratio) * m.shear_modulus_Pa * paper.area()};
}
}  // namespace

TEST(BeamTheory, CowperThinTubeLimit) {
  // k -> 2 (1 + nu) / (4 + 3 nu) as the wall gets thin (Cowper 1966).
  const TubeSection thin{10e-3, 1e-6};
  EXPECT_NEAR(cowper_shear_coefficient(thin, 0.3), 2 * 1.3 / (4 + 0.9), 1e-5);
  // Solid circle: 6 (1 + nu) / (7 + 6 nu).
  const TubeSection solid{10e-3, 5e-3};
  EXPECT_NEAR(cowper_shear_coefficient(solid, 0.3), 6 * 1.3 / (7 + 1.8), 1e-12);
}

TEST(TimoshenkoFe, PointLoadEqualsClosedForm) {
  for (double L : {20e-3, 71e-3, 150e-3})
    for (double a : {0.0, 5e-3, 30e-3})
      for (const BeamMaterial& m : {iso, BeamMaterial{1.9363e9, 0.069e9, 0.4}}) {
        const TimoshenkoFeResult fe = solve_timoshenko_fe(beam_of(L, a, m), 1.0, 0.0);
        const double exact = timoshenko_compliance(L, paper, m);
        EXPECT_NEAR(fe.midspan_deflection_m / exact, 1.0, 1e-8) << "L " << L << " a " << a;
        // The support rotation F L^2 / (16 EI) is a second, independent check.
        EXPECT_NEAR(std::abs(fe.support_rotation_rad) * 16 * m.axial_modulus_Pa * paper.second_moment() /
                        (L * L), 1.0, 1e-8);
      }
}

TEST(TimoshenkoFe, SelfWeightWithOverhangsEqualsClosedForm) {
  const double q = 1.67e-3 * 9.80665;
  for (double L : {30e-3, 71e-3})
    for (double a : {0.0, 5e-3, 20e-3}) {
      const TimoshenkoFeResult fe = solve_timoshenko_fe(beam_of(L, a, iso), 0.0, q);
      const double exact = timoshenko_uniform_load_deflection(L, a, q, paper, iso);
      EXPECT_NEAR(fe.midspan_deflection_m / exact, 1.0, 1e-8) << "L " << L << " a " << a;
    }
}

TEST(TimoshenkoFe, OverhangsHogTheSpanUnderSelfWeight) {
  const double q = 1.0;
  EXPECT_LT(euler_bernoulli_uniform_load_deflection(71e-3, 10e-3, q, paper, iso),
            euler_bernoulli_uniform_load_deflection(71e-3, 0.0, q, paper, iso));
}

TEST(TimoshenkoFe, LinearElementsWouldNotBeExact) {
  // The check above can fail: with w of degree 2 (theta linear) the point-load solution is not
  // in the trial space on one cell per segment, and the deflection is visibly off.
  const TimoshenkoFeResult fe = solve_timoshenko_fe(beam_of(71e-3, 5e-3, iso), 1.0, 0.0, 1, 2);
  EXPECT_GT(std::abs(fe.midspan_deflection_m / timoshenko_compliance(71e-3, paper, iso) - 1.0),
            1e-6);
}
