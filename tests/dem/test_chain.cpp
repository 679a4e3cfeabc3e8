// A simply supported chain of bonded spheres loaded at midspan against the closed-form discrete
// Timoshenko chain: delta = F L^3/(48 k_b l) (1 - 1/(4 m^2)) + F L/(4 k_s l), within 0.5 %.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/solver/time_step.h"
#include "dem/system.h"

using namespace straw::dem;

namespace {
double chain_deflection(int m, BondPairing pairing, double ks_per_area, double* expected) {
  const double r = 1e-3, l = 2e-3, F = 1e-5;  // small: no membrane stiffening between the pins
  straw::dem::BondParameters p;
  p.disk_radius_m = 1e-3;
  p.normal_stiffness_per_area_N_per_m3 = 1e10;
  p.shear_stiffness_per_area_N_per_m3 = ks_per_area;
  p.critical_normal_stress_Pa = p.critical_shear_stress_Pa = 1e30;
  System s;
  s.bond_law.emplace(p, pairing);
  for (int i = 0; i <= 2 * m; ++i) {
    RigidBody b;
    b.mass = 1e-6;
    // Static answer does not depend on inertia: a large one slows the fast rotational modes.
    b.principal_inertia = Vec3::Constant(b.mass * l * l);
    b.x = Vec3(i * l, 0, 0);
    b.fixed_translation = (i == 0 || i == 2 * m);  // pins: rotation free
    s.add_body(b);
    s.add_sphere(i, Vec3::Zero(), r);
  }
  for (int i = 0; i < 2 * m; ++i) s.bonds.add(i, i + 1, Vec3::Zero(), Vec3::Zero(), s.bodies);
  s.external_force[m] = Vec3(0, 0, -F);
  s.dt = 0.5 * bond_mode_estimate(s).critical_dt();
  s.local_damping = 0.7;
  s.initialise();
  const double L = 2 * m * l;
  const double kb = s.bond_law->bending_stiffness(), ksA = s.bond_law->shear_stiffness();
  *expected = F * L * L * L / (48 * kb * l) * (1 - 1.0 / (4.0 * m * m)) + F * L / (4 * ksA * l);
  double last = 0;
  for (int it = 0; it < 400; ++it) {
    for (int k = 0; k < 1000; ++k) s.step();
    const double d = -s.bodies[m].x.z();
    if (it > 10 && std::abs(d - last) < 1e-9 * d) break;
    last = d;
  }
  return -s.bodies[m].x.z();
}
}  // namespace

TEST(BondedChain, SimplySupportedMidspanLoadMatchesDiscreteTimoshenko) {
  for (int m : {2, 5, 10}) {
    double expected = 0;
    const double d = chain_deflection(m, BondPairing::potyondy_cundall, 4e9, &expected);
    EXPECT_NEAR(d, expected, 0.005 * expected) << "m = " << m;
  }
}

TEST(BondedChain, ShearDominatedChain) {
  double expected = 0;
  const double d = chain_deflection(3, BondPairing::potyondy_cundall, 1e7, &expected);  // soft shear
  EXPECT_NEAR(d, expected, 0.005 * expected);
}

TEST(BondedChain, PaperLiteralPairingBendsWithShearStiffnessAndJ) {
  double expected = 0;
  const double d = chain_deflection(5, BondPairing::paper_literal, 4e9, &expected);
  EXPECT_NEAR(d, expected, 0.005 * expected);
}
