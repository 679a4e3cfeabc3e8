// Parallel bond (Eq. 1-5): a bonded pair driven kinematically in tension, shear, bending and twist;
// a rigidly rotated pair; breakage exactly at the critical stresses.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/bond/parallel_bond.h"

using namespace straw::dem;

namespace {

struct Pair {
  std::vector<RigidBody> bodies{2};
  BondSet bonds;
  ParallelBondLaw law;
  double dt = 1e-6;
  std::vector<Vec3> F{2}, T{2};
  int broken = 0;

  explicit Pair(const straw::dem::BondParameters& p, BondPairing pairing = BondPairing::potyondy_cundall,
                double l = 1.5e-3)
      : law(p, pairing) {
    for (auto& b : bodies) {
      b.mass = 1e-6;
      b.principal_inertia = Vec3::Constant(1e-12);
    }
    bodies[1].x = Vec3(l, 0, 0);
    bonds.add(0, 1, Vec3::Zero(), Vec3::Zero(), bodies);
  }
  /// One step with the velocities as set: forces at the current state, then move kinematically.
  void step() {
    std::vector<Mat3> R = {bodies[0].rotation(), bodies[1].rotation()};
    F.assign(2, Vec3::Zero());
    T.assign(2, Vec3::Zero());
    broken += update_bonds(bonds, law, bodies, R, dt, F, T);
    for (auto& b : bodies) {
      b.x += dt * b.v;
      const double a = b.w.norm() * dt;
      if (a > 0) b.q = (Quat(Eigen::AngleAxisd(a, b.w.normalized())) * b.q).normalized();
    }
  }
};

straw::dem::BondParameters params() {
  straw::dem::BondParameters p;
  p.disk_radius_m = 2.11e-3;
  p.normal_stiffness_per_area_N_per_m3 = 9.48e9;
  p.shear_stiffness_per_area_N_per_m3 = 4.67e9;
  p.critical_normal_stress_Pa = 1e30;
  p.critical_shear_stress_Pa = 1e30;
  return p;
}
const double A = M_PI * std::pow(2.11e-3, 2), J = 0.5 * M_PI * std::pow(2.11e-3, 4), I = J / 2;
const double kn = 9.48e9, ks = 4.67e9;
}  // namespace

TEST(ParallelBond, SectionEq2Eq3) {
  ParallelBondLaw law(params(), BondPairing::potyondy_cundall);
  EXPECT_DOUBLE_EQ(law.area(), A);
  EXPECT_DOUBLE_EQ(law.polar_moment(), J);
  EXPECT_DOUBLE_EQ(law.bending_stiffness(), kn * I);
  EXPECT_DOUBLE_EQ(law.twist_stiffness(), ks * J);
  ParallelBondLaw lit(params(), BondPairing::paper_literal);
  EXPECT_DOUBLE_EQ(lit.bending_stiffness(), ks * J);
  EXPECT_DOUBLE_EQ(lit.twist_stiffness(), kn * J);
}

TEST(ParallelBond, TensionEq1) {
  Pair p(params());
  p.bodies[1].v = Vec3(1e-3, 0, 0);
  for (int i = 0; i < 100; ++i) p.step();
  const double delta = 100 * 1e-3 * p.dt;
  EXPECT_NEAR(p.F[1].x(), -kn * A * delta, 1e-9 * kn * A * delta);
  EXPECT_NEAR(p.F[0].x(), kn * A * delta, 1e-9 * kn * A * delta);
  EXPECT_NEAR(p.T[1].norm(), 0.0, 1e-18);
}

TEST(ParallelBond, ShearEq1) {
  Pair p(params());
  p.bodies[1].v = Vec3(0, 1e-4, 0);  // 1e-8 m total: the axis turns by 7e-6 rad only
  for (int i = 0; i < 100; ++i) p.step();
  const double delta = 100 * 1e-4 * p.dt;
  EXPECT_NEAR(p.bonds.force[0].y(), -ks * A * delta, 1e-5 * ks * A * delta);
  // Moment balance: the shear force acts at the bond centre, half a spacing from each body.
  EXPECT_NEAR(p.T[1].z(), 0.75e-3 * ks * A * delta, 1e-4 * 0.75e-3 * ks * A * delta);
}

TEST(ParallelBond, BendingAndTwistEq1BothPairings) {
  for (BondPairing pairing : {BondPairing::potyondy_cundall, BondPairing::paper_literal}) {
    const double k_bend = pairing == BondPairing::potyondy_cundall ? kn * I : ks * J;
    const double k_twist = pairing == BondPairing::potyondy_cundall ? ks * J : kn * J;
    {
      Pair p(params(), pairing);
      p.bodies[1].w = Vec3(0, 1e-3, 0);  // bending about y
      for (int i = 0; i < 100; ++i) p.step();
      const double theta = 100 * 1e-3 * p.dt;
      EXPECT_NEAR(p.bonds.moment[0].y(), -k_bend * theta, 1e-6 * k_bend * theta);
      // The bond centre moves with body b's rotation: shear w x (xc - xb) = +theta l/2 along z.
      EXPECT_NEAR(p.bonds.force[0].z(), -ks * A * theta * 0.75e-3, 1e-6 * ks * A * theta * 0.75e-3);
    }
    {
      Pair p(params(), pairing);
      p.bodies[1].w = Vec3(1e-3, 0, 0);  // twist about the axis
      for (int i = 0; i < 100; ++i) p.step();
      const double theta = 100 * 1e-3 * p.dt;
      EXPECT_NEAR(p.bonds.moment[0].x(), -k_twist * theta, 1e-6 * k_twist * theta);
      EXPECT_NEAR(p.bonds.force[0].norm(), 0.0, 1e-15);
    }
  }
}

TEST(ParallelBond, RigidRotationCarriesNoForceAndKeepsBondFrameLoads) {
  Pair p(params());
  // Preload: some tension, shear and bending.
  p.bodies[1].v = Vec3(1e-3, 2e-4, 0);
  p.bodies[1].w = Vec3(0, 0, 1e-3);
  for (int i = 0; i < 50; ++i) p.step();
  const Vec3 F0 = p.bonds.force[0], M0 = p.bonds.moment[0];
  const Vec3 n0 = (p.bodies[1].x - p.bodies[0].x).normalized();
  // Rigid rotation of the pair about its midpoint: 90 degrees about z, then 90 about the bond axis.
  auto rotate_rigidly = [&](const Vec3& omega, int steps) {
    const Vec3 O = 0.5 * (p.bodies[0].x + p.bodies[1].x);
    for (int i = 0; i < steps; ++i) {
      for (auto& b : p.bodies) {
        b.v = omega.cross(b.x - O);
        b.w = omega;
      }
      std::vector<Mat3> R = {p.bodies[0].rotation(), p.bodies[1].rotation()};
      p.F.assign(2, Vec3::Zero());
      p.T.assign(2, Vec3::Zero());
      update_bonds(p.bonds, p.law, p.bodies, R, p.dt, p.F, p.T);
      const Quat dq(Eigen::AngleAxisd(omega.norm() * p.dt, omega.normalized()));
      for (auto& b : p.bodies) {  // exact rigid motion, not the chord
        b.x = O + dq * (b.x - O);
        b.q = (dq * b.q).normalized();
      }
    }
  };
  const int n = 2000;
  const double w = M_PI / 2 / (n * p.dt);
  rotate_rigidly(Vec3(0, 0, w), n);
  rotate_rigidly(w * (p.bodies[1].x - p.bodies[0].x).normalized(), n);
  // Expected: the preload turned by the same two rotations.
  const Quat q1(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  const Vec3 n1 = q1 * n0;
  const Quat q = Quat(Eigen::AngleAxisd(M_PI / 2, n1)) * q1;
  // The stored loads must follow with errors of order (omega dt)^2 per step only.
  EXPECT_NEAR((p.bonds.force[0] - q * F0).norm(), 0.0, 1e-6 * F0.norm());
  EXPECT_NEAR((p.bonds.moment[0] - q * M0).norm(), 0.0, 1e-6 * M0.norm());

  // An unloaded pair, rigidly rotated, carries no force.
  Pair u(params());
  std::swap(p.bodies, u.bodies);
  std::swap(p.bonds, u.bonds);
  rotate_rigidly(Vec3(0.3, -0.2, 1.0).normalized() * w, 2 * n);
  EXPECT_LT(p.bonds.force[0].norm(), 1e-12);
  EXPECT_LT(p.bonds.moment[0].norm(), 1e-15);
}

TEST(ParallelBond, BreaksExactlyAtTheCriticalStresses) {
  // Tension: sigma = F/A grows by kn u dt per step; the bond must break on the first step past
  // sigma_c and not before.
  {
    auto prm = params();
    prm.critical_normal_stress_Pa = 0.05e9;
    Pair p(prm);
    const double u = 1.0, per_step = kn * u * p.dt;  // Pa per step
    p.bodies[1].v = Vec3(u, 0, 0);
    const int n_break = static_cast<int>(std::floor(prm.critical_normal_stress_Pa / per_step)) + 1;
    for (int i = 1; i < n_break; ++i) {
      p.step();
      ASSERT_EQ(p.broken, 0) << "broke early at step " << i;
    }
    p.step();
    EXPECT_EQ(p.broken, 1);
    EXPECT_TRUE(p.bonds.broken[0]);
    EXPECT_EQ(p.F[1].norm(), 0.0);  // a broken bond carries nothing
  }
  // Twist: tau = |M_n| R / J (no factor 2, see parallel_bond.h).
  {
    auto prm = params();
    prm.critical_shear_stress_Pa = 0.025e9;
    Pair p(prm);
    const double w = 1e3, per_step = ks * J * w * p.dt * 2.11e-3 / J;
    p.bodies[1].w = Vec3(w, 0, 0);
    const int n_break = static_cast<int>(std::floor(prm.critical_shear_stress_Pa / per_step)) + 1;
    for (int i = 1; i < n_break; ++i) {
      p.step();
      ASSERT_EQ(p.broken, 0) << "broke early at step " << i;
    }
    p.step();
    EXPECT_EQ(p.broken, 1);
  }
  // Stresses of Eq. 4-5 for given loads.
  ParallelBondLaw law(params(), BondPairing::potyondy_cundall);
  const BondStress s = law.stresses(10.0, 4.0, 1e-3, 2e-3);
  EXPECT_NEAR(s.sigma_max_Pa, 10.0 / A + 2 * 1e-3 * 2.11e-3 / J, 1e-9);
  EXPECT_NEAR(s.tau_max_Pa, 4.0 / A + 2e-3 * 2.11e-3 / J, 1e-9);
}
