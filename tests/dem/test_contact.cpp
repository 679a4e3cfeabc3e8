// Hertz-Mindlin: normal force against the closed form, restitution of a bounce, Mindlin stiffness.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/system.h"

using namespace straw::dem;

namespace {
const ElasticMaterial straw_mat{1e6, 0.4}, steel{10e9, 0.3};

/// One free sphere above a plane z = 0, moving down at v0; returns the rebound speed ratio.
double bounce(double e, double v0, double r = 1e-3, double rho = 215) {
  System s;
  RigidBody b;
  b.mass = rho * 4.0 / 3.0 * M_PI * r * r * r;
  b.principal_inertia = Vec3::Constant(0.4 * b.mass * r * r);
  b.x = Vec3(0, 0, r * 1.0001);
  b.v = Vec3(0, 0, -v0);
  const int id = s.add_body(b);
  s.add_sphere(id, Vec3::Zero(), r);
  s.walls.push_back(Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ()));
  s.sphere_wall.emplace(straw_mat, steel, InteractionParameters{e, 0.0, 0.0});
  // Contact duration ~ 3 (m^2 / (R E*^2 v0))^(1/5); resolve it with ~2000 steps.
  const double Es = s.sphere_wall->effective_youngs_modulus();
  const double tc = 2.87 * std::pow(b.mass * b.mass / (r * Es * Es * v0), 0.2);
  s.dt = tc / 2000;
  s.initialise();
  bool touched = false;
  for (int i = 0; i < 200000; ++i) {
    s.step();
    if (s.wall_contacts() > 0) touched = true;
    if (touched && s.wall_contacts() == 0 && s.bodies[0].v.z() > 0) break;
  }
  EXPECT_TRUE(touched);
  return s.bodies[0].v.z() / v0;
}
}  // namespace

TEST(HertzMindlin, NormalForceMatchesHertz) {
  HertzMindlin hm(straw_mat, steel, {0.2, 0.8, 0.0});
  const double Es = 1.0 / ((1 - 0.16) / straw_mat.youngs_modulus() + (1 - 0.09) / steel.youngs_modulus());
  const double R = 1e-3;
  for (double d : {1e-6, 1e-5, 1e-4, 3e-4}) {
    Vec3 xi = Vec3::Zero();
    const ContactForce f = hm.compute(d, Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), R, 1e-6, R, 1e-7, xi);
    const double expected = 4.0 / 3.0 * Es * std::sqrt(R) * std::pow(d, 1.5);
    EXPECT_NEAR(f.normal_force, expected, 1e-12 * expected) << d;
    EXPECT_NEAR(f.force.z(), expected, 1e-12 * expected);
  }
}

TEST(HertzMindlin, RestitutionOfABounceWithinOnePercent) {
  for (double e : {0.2, 0.5, 0.9}) {
    const double measured = bounce(e, 0.1);
    EXPECT_NEAR(measured, e, 0.01 * e) << "set e = " << e;
  }
}

TEST(HertzMindlin, RestitutionIndependentOfImpactSpeed) {
  EXPECT_NEAR(bounce(0.2, 0.01), bounce(0.2, 1.0), 0.01 * 0.2);
}

TEST(HertzMindlin, MindlinTangentialStiffness) {
  HertzMindlin hm(straw_mat, steel, {1.0, 0.8, 0.0});  // e = 1: no damping
  const double Gs = 1.0 / ((2 - 0.4) / 1e6 + (2 - 0.3) / 10e9);
  const double R = 1e-3, d = 1e-4, dt = 1e-6;
  Vec3 xi = Vec3::Zero();
  // Slide the contact point by 10 x 1e-8 m along x at a fixed overlap: small, below the Coulomb limit.
  ContactForce f;
  for (int i = 0; i < 10; ++i) f = hm.compute(d, Vec3::UnitZ(), Vec3(1e-2, 0, 0), Vec3::Zero(), R, 1e-6, R, dt, xi);
  const double St = 8 * Gs * std::sqrt(R * d);
  EXPECT_NEAR(hm.tangential_stiffness(d, R), St, 1e-12 * St);
  const double damping_free = -St * 1e-7;  // e = 1: F_t = -S_t xi
  EXPECT_NEAR(f.force.x(), damping_free, 1e-9 * std::abs(damping_free));
  // Beyond the limit: Coulomb.
  for (int i = 0; i < 100000; ++i) f = hm.compute(d, Vec3::UnitZ(), Vec3(1e-2, 0, 0), Vec3::Zero(), R, 1e-6, R, dt, xi);
  EXPECT_NEAR(std::abs(f.force.x()), 0.8 * f.normal_force, 1e-12);
}

// While a contact slides, its spring holds the elastic part of the limited force only; the damping
// part is the velocity's and goes when the sliding stops (LAMMPS pair granular, gran/*/history:
// xi = -(F_limited - F_damping) / k_t).  Stored with the damping part, it would be counted
// again at the next step: the force at rest would stay at the Coulomb limit.
TEST(HertzMindlin, SlidingSpringHoldsOnlyTheElasticPart) {
  HertzMindlin hm(straw_mat, steel, {0.2, 0.8, 0.0});  // e = 0.2: tangential damping on
  const double R = 1e-3, d = 1e-4, dt = 1e-6, m = 1e-6, v = 1e-2;
  Vec3 xi = Vec3::Zero();
  ContactForce f;
  for (int i = 0; i < 100000; ++i) f = hm.compute(d, Vec3::UnitZ(), Vec3(v, 0, 0), Vec3::Zero(), R, m, R, dt, xi);
  const double limit = 0.8 * hm.normal_elastic_force(d, R);  // no normal motion: no normal damping
  ASSERT_NEAR(std::abs(f.force.x()), limit, 1e-12 * limit);  // sliding
  const double le = std::log(0.2), beta = le / std::sqrt(le * le + M_PI * M_PI);
  const double damping = 2 * std::sqrt(5.0 / 6.0) * -beta * std::sqrt(hm.tangential_stiffness(d, R) * m) * v;
  ASSERT_GT(damping, 1e-3 * limit);  // the test means something
  EXPECT_NEAR(-hm.tangential_stiffness(d, R) * xi.x(), -(limit - damping), 1e-9 * limit);
  // The sliding stops: the force is the spring's, the elastic part, below the limit.
  f = hm.compute(d, Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), R, m, R, dt, xi);
  EXPECT_NEAR(f.force.x(), -(limit - damping), 1e-9 * limit);
}

TEST(HertzMindlin, RollingFrictionTorque) {
  HertzMindlin hm(straw_mat, steel, {1.0, 0.8, 0.01});
  Vec3 xi = Vec3::Zero();
  const ContactForce f = hm.compute(1e-4, Vec3::UnitZ(), Vec3::Zero(), Vec3(0, 3.0, 0), 1e-3, 1e-6, 1e-3, 1e-7, xi);
  EXPECT_NEAR(f.rolling_torque.y(), -0.01 * f.normal_force * 1e-3, 1e-15);
  EXPECT_NEAR(f.rolling_torque.x(), 0.0, 1e-20);
}

TEST(HertzMindlin, SphereSphereAndCylinderWallInTheSystem) {
  // Two straw spheres overlapping by delta: the first step's impulse gives the Hertz force with
  // R* = r/2; a sphere on the outside of a cylinder of radius R: R* = r R / (r + R).
  const double r = 1e-3, delta = 5e-5, dt = 1e-9, m = 1e-6;
  auto body = [&](const Vec3& x) {
    RigidBody b;
    b.mass = m;
    b.principal_inertia = Vec3::Constant(0.4 * m * r * r);
    b.x = x;
    return b;
  };
  {
    System s;
    s.add_body(body(Vec3::Zero()));
    s.add_body(body(Vec3(2 * r - delta, 0, 0)));
    s.add_sphere(0, Vec3::Zero(), r);
    s.add_sphere(1, Vec3::Zero(), r);
    s.sphere_sphere.emplace(straw_mat, straw_mat, InteractionParameters{0.5, 0.5, 0.0});
    s.dt = dt;
    s.initialise();
    s.step();
    const double F = s.bodies[1].v.x() * m / dt;
    const double expected = s.sphere_sphere->normal_elastic_force(delta, 0.5 * r);
    const double Es = straw_mat.youngs_modulus() / (2 * (1 - 0.16));
    EXPECT_NEAR(expected, 4.0 / 3.0 * Es * std::sqrt(0.5 * r) * std::pow(delta, 1.5), 1e-12 * expected);
    EXPECT_NEAR(F, expected, 1e-9 * expected);
    EXPECT_NEAR(s.bodies[0].v.x() * m / dt, -expected, 1e-9 * expected);
  }
  {
    System s;
    const double R = 4e-3;
    s.add_body(body(Vec3(0, 0, R + r - delta)));
    s.add_sphere(0, Vec3::Zero(), r);
    s.walls.push_back(Wall::cylinder("indenter", Vec3::Zero(), Vec3::UnitY(), R));
    s.sphere_wall.emplace(straw_mat, steel, InteractionParameters{0.5, 0.5, 0.0});
    s.dt = dt;
    s.initialise();
    s.step();
    const double expected = s.sphere_wall->normal_elastic_force(delta, r * R / (r + R));
    EXPECT_NEAR(s.bodies[0].v.z() * m / dt, expected, 1e-9 * expected);
    EXPECT_NEAR(s.walls[0].force.z(), -expected, 1e-9 * expected);
  }
}
