// Clump mass properties against independent integrations, energy conservation without damping,
// linked cells against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem/bodies/clump.h"
#include "dem/neighbors/linked_cells.h"
#include "dem/solver/time_step.h"
#include "dem/straw/straw_builder.h"
#include "dem/system.h"

using namespace straw::dem;

namespace {
/// Independent check: a plain 3D midpoint voxel count (no column intervals).
UnionMassProperties voxel_union(const std::vector<SphereShape>& sp, int n) {
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const auto& s : sp) {
    lo = lo.cwiseMin(s.centre - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(s.centre + Vec3::Constant(s.radius));
  }
  const Vec3 h = (hi - lo) / n;
  double m0 = 0;
  Vec3 m1 = Vec3::Zero();
  Mat3 m2 = Mat3::Zero();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 p = lo + Vec3((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        bool inside = false;
        for (const auto& s : sp)
          if ((p - s.centre).squaredNorm() < s.radius * s.radius) {
            inside = true;
            break;
          }
        if (!inside) continue;
        m0 += 1;
        m1 += p;
        m2 += p * p.transpose();
      }
  const double dv = h.x() * h.y() * h.z();
  UnionMassProperties u;
  u.volume = m0 * dv;
  u.centroid = m1 / m0;
  const Mat3 sec = m2 * dv - u.volume * u.centroid * u.centroid.transpose();
  u.inertia_per_density = sec.trace() * Mat3::Identity() - sec;
  return u;
}
}  // namespace

TEST(Clump, SingleSphereExact) {
  const double r = 1e-3;
  const auto u = union_mass_properties({{Vec3(0.1e-3, 0, 0), r}}, 400);
  const double V = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(u.volume, V, 1e-4 * V);
  EXPECT_NEAR(u.inertia_per_density(0, 0), 0.4 * V * r * r, 2e-4 * V * r * r);
  EXPECT_NEAR(u.centroid.x(), 0.1e-3, 1e-9);
}

TEST(Clump, TwoOverlappingSpheresCountTheLensOnce) {
  const double r = 1e-3, d = 1e-3;  // centres 1 mm apart
  const auto u = union_mass_properties({{Vec3::Zero(), r}, {Vec3(d, 0, 0), r}}, 400);
  const double V = 4.0 / 3.0 * M_PI * r * r * r;
  const double lens = M_PI * (4 * r + d) * std::pow(2 * r - d, 2) / 12.0;  // lens of two equal spheres
  EXPECT_NEAR(u.volume, 2 * V - lens, 2e-4 * V);
  EXPECT_NEAR(u.centroid.x(), 0.5 * d, 1e-9);
}

TEST(Clump, StrawUnitAgainstVoxelIntegration) {
  UnitGeometry g;
  const auto sp = unit_spheres(g);
  const auto a = union_mass_properties(sp, 400);
  const auto b = voxel_union(sp, 160);
  EXPECT_NEAR(a.volume, b.volume, 5e-3 * b.volume);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(a.inertia_per_density(i, i), b.inertia_per_density(i, i), 5e-3 * b.inertia_per_density(i, i));
  EXPECT_LT(std::abs(a.inertia_per_density(0, 1)), 1e-3 * a.inertia_per_density(0, 0));
  // The union is much less than 32 separate spheres.
  EXPECT_LT(a.volume, 0.5 * 32 * 4.0 / 3.0 * M_PI * 1e-9);
}

TEST(Clump, PrincipalFrameReproducesTheTensor) {
  // An asymmetric clump: three spheres off-axis.
  std::vector<SphereShape> sp = {
      {Vec3(0, 0, 0), 1e-3}, {Vec3(1.2e-3, 0.3e-3, 0), 0.8e-3}, {Vec3(0.2e-3, 1.1e-3, 0.5e-3), 0.6e-3}};
  const ClumpTemplate c = make_clump(sp, 1000.0, 300);
  const auto u = union_mass_properties(sp, 300);
  const Mat3 R = c.orientation.toRotationMatrix();
  const Mat3 I_world = R * c.principal_inertia.asDiagonal() * R.transpose();
  EXPECT_NEAR((I_world - 1000.0 * u.inertia_per_density).norm(), 0.0, 1e-9 * I_world.norm());
  for (std::size_t i = 0; i < sp.size(); ++i)
    EXPECT_NEAR((c.centre + R * c.spheres[i].centre - sp[i].centre).norm(), 0.0, 1e-12);
}

TEST(Energy, FreeAsymmetricClumpConservesEnergyAndMomentum) {
  std::vector<SphereShape> sp = {
      {Vec3(0, 0, 0), 1e-3}, {Vec3(1.2e-3, 0.3e-3, 0), 0.8e-3}, {Vec3(0.2e-3, 1.1e-3, 0.5e-3), 0.6e-3}};
  const ClumpTemplate c = make_clump(sp, 1000.0, 200);
  System s;
  RigidBody b;
  b.mass = c.mass;
  b.principal_inertia = c.principal_inertia;
  b.q = c.orientation;
  s.add_body(b);
  s.bodies[0].set_angular_velocity(Vec3(30, 5, 20));  // near no principal axis: it precesses
  s.dt = 1e-5;
  s.initialise();
  const double E0 = s.kinetic_energy();
  const Vec3 L0 = s.bodies[0].L;
  for (int i = 0; i < 100000; ++i) s.step();  // ~300 turns
  EXPECT_NEAR(s.kinetic_energy(), E0, 1e-3 * E0);
  EXPECT_NEAR((s.bodies[0].L - L0).norm(), 0.0, 1e-12 * L0.norm());
}

TEST(Leapfrog, StagedStepOfAllBodiesIsBitForBitTheBodyByBodyStep) {
  // advance_all (the engine's) against advance body by body (the integrator as written): random
  // asymmetric bodies, some with translation or rotation held, random loads, 50 steps.
  std::mt19937 rng(4711);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<RigidBody> staged(7);
  for (std::size_t i = 0; i < staged.size(); ++i) {
    RigidBody& b = staged[i];
    b.mass = 1e-4 * (2 + u(rng));
    b.principal_inertia = Vec3(1e-9 * (2 + u(rng)), 2e-9 * (2 + u(rng)), 3e-9 * (2 + u(rng)));
    b.x = Vec3(u(rng), u(rng), u(rng));
    b.v = Vec3(u(rng), u(rng), u(rng));
    b.q = Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    b.set_angular_velocity(Vec3(100 * u(rng), 100 * u(rng), 2000 * u(rng)));  // one step also > 1e-3 rad
    b.fixed_translation = i == 2;
    b.fixed_rotation = i == 4;
  }
  std::vector<RigidBody> one_by_one = staged;
  const double dt = 1e-6;
  for (int step = 0; step < 50; ++step) {
    std::vector<Vec3> F(staged.size()), T(staged.size());
    for (std::size_t i = 0; i < staged.size(); ++i) {
      F[i] = Vec3(u(rng), u(rng), u(rng));
      T[i] = 1e-6 * Vec3(u(rng), u(rng), u(rng));
    }
    advance_all(staged, F, T, dt);
    for (std::size_t i = 0; i < one_by_one.size(); ++i) advance(one_by_one[i], F[i], T[i], dt);
  }
  for (std::size_t i = 0; i < staged.size(); ++i) {
    EXPECT_EQ(staged[i].x, one_by_one[i].x) << i;
    EXPECT_EQ(staged[i].v, one_by_one[i].v) << i;
    EXPECT_EQ(staged[i].L, one_by_one[i].L) << i;
    EXPECT_EQ(staged[i].w, one_by_one[i].w) << i;
    EXPECT_EQ(staged[i].q.coeffs(), one_by_one[i].q.coeffs()) << i;
  }
  EXPECT_NE(staged[0].q.coeffs(), Quat::Identity().coeffs());
}

TEST(Energy, VibratingBondedChainWithoutDamping) {
  straw::dem::BondParameters p;
  p.disk_radius_m = 1e-3;
  p.critical_normal_stress_Pa = p.critical_shear_stress_Pa = 1e30;
  System s;
  s.bond_law.emplace(p, BondPairing::potyondy_cundall);
  for (int i = 0; i < 6; ++i) {
    RigidBody b;
    b.mass = 4e-6;
    b.principal_inertia = Vec3::Constant(0.4 * 4e-6 * 1e-6);
    b.x = Vec3(i * 2e-3, 0, 0);
    s.add_body(b);
    s.add_sphere(i, Vec3::Zero(), 1e-3);
  }
  for (int i = 0; i < 5; ++i) s.bonds.add(i, i + 1, Vec3::Zero(), Vec3::Zero(), s.bodies);
  s.bodies[2].v = Vec3(1e-3, 2e-3, -1e-3);  // kick: axial, shear and bending modes
  s.bodies[4].set_angular_velocity(Vec3(0.5, 1.0, 0.2));
  s.dt = 0.02 * bond_mode_estimate(s).critical_dt();
  s.initialise();
  const double E0 = s.kinetic_energy() + s.bond_energy();
  double worst = 0;
  // Leapfrog velocities live at half steps: the kinetic energy at step n uses their mean, the bond
  // energy the loads computed at x(n).
  for (int i = 0; i < 20000; ++i) {
    std::vector<RigidBody> before = s.bodies;
    s.step();
    double ke = 0;
    for (std::size_t k = 0; k < s.bodies.size(); ++k) {
      const Vec3 v = 0.5 * (before[k].v + s.bodies[k].v), w = 0.5 * (before[k].w + s.bodies[k].w);
      const Vec3 L = 0.5 * (before[k].L + s.bodies[k].L);
      ke += 0.5 * s.bodies[k].mass * v.squaredNorm() + 0.5 * w.dot(L);
    }
    if (i > 0) worst = std::max(worst, std::abs(ke + s.bond_energy() - E0));
  }
  EXPECT_LT(worst, 1e-3 * E0);
}

TEST(TimeStep, PowerIterationFindsTheAnalyticPairFrequency) {
  // Two free spheres on one axial bond: omega_axial = sqrt(k (1/m1 + 1/m2)); rotations locked.
  straw::dem::BondParameters p;
  p.disk_radius_m = 1e-3;
  System s;
  s.bond_law.emplace(p, BondPairing::potyondy_cundall);
  for (int i = 0; i < 2; ++i) {
    RigidBody b;
    b.mass = 2e-6;
    b.principal_inertia = Vec3::Constant(1e-3);  // huge: rotational modes slow
    b.x = Vec3(i * 2e-3, 0, 0);
    s.add_body(b);
  }
  s.bonds.add(0, 1, Vec3::Zero(), Vec3::Zero(), s.bodies);
  const auto e = bond_mode_estimate(s);
  const double k = std::max(s.bond_law->axial_stiffness(), s.bond_law->shear_stiffness());
  EXPECT_NEAR(e.omega_translational, std::sqrt(k * 2 / 2e-6), 1e-6 * std::sqrt(k / 1e-6));
}

TEST(LinkedCells, SameAsBruteForce) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(0, 1e-2);
  std::vector<Vec3> x(600);
  std::vector<double> r(600);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Vec3(U(gen), U(gen), 0.2 * U(gen));
    r[i] = 2e-4 + 0.05 * U(gen);
  }
  LinkedCells cells;
  std::vector<std::pair<int, int>> pairs, brute;
  cells.find_pairs(x, r, 0.0, 0.0, [](int, int) { return true; }, pairs);
  for (int i = 0; i < 600; ++i)
    for (int j = i + 1; j < 600; ++j)
      if ((x[i] - x[j]).norm() < r[i] + r[j]) brute.emplace_back(i, j);
  EXPECT_EQ(pairs, brute);
  EXPECT_GT(brute.size(), 10u);
}
