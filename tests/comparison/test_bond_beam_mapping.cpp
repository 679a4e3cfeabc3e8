// The closed-form bond-to-beam mapping: ring sums, inverse, discrete chain against continuum.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "compare/comparison/bond_beam_mapping.h"

using namespace straw::comparison;

namespace {
InterfaceBonds ring(int n, double Rc, double Rb, double h, double phase = 0.3) {
  InterfaceBonds b;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2 * std::numbers::pi * i / n;
    b.positions_m.emplace_back(Rc * std::cos(a), Rc * std::sin(a));
  }
  b.disk_radius_m = Rb;
  b.pitch_m = h;
  return b;
}
}  // namespace

TEST(BondBeamMapping, EvenRingMatchesClosedForm) {
  // EI = h k_n (N A R_c^2 / 2 + N I_b) for an even ring of N >= 3 bonds, at any phase.
  const double Rc = 1.67e-3, Rb = 0.4e-3, h = 1.5e-3, kn = 9.48e9, kt = 4.67e9;
  for (int n : {3, 4, 16}) {
    const auto r = beam_rigidities(ring(n, Rc, Rb, h), {kn, kt}, BondPairing::potyondy_cundall);
    const double A = std::numbers::pi * Rb * Rb, Ib = std::numbers::pi * std::pow(Rb, 4) / 4;
    EXPECT_NEAR(r.EI_Nm2 / (h * kn * (n * A * Rc * Rc / 2 + n * Ib)), 1.0, 1e-12) << n;
    EXPECT_NEAR(r.GA_N / (h * kt * n * A), 1.0, 1e-12);
    EXPECT_NEAR(r.GJ_Nm2 / (h * kt * (n * A * Rc * Rc + n * 2 * Ib)), 1.0, 1e-12);
    EXPECT_NEAR(r.EA_N / (h * kn * n * A), 1.0, 1e-12);
  }
}

TEST(BondBeamMapping, AxisBondIsTheBondDiskAlone) {
  InterfaceBonds b{{Eigen::Vector2d::Zero()}, 2.11e-3, 1.5e-3};
  const auto r = beam_rigidities(b, {9.48e9, 4.67e9}, BondPairing::potyondy_cundall);
  EXPECT_NEAR(r.EI_Nm2, 1.5e-3 * 9.48e9 * std::numbers::pi * std::pow(2.11e-3, 4) / 4, 1e-15);
  // The literal pairing drives bending by k_tb J = k_tb 2 I_b.
  const auto lit = beam_rigidities(b, {9.48e9, 4.67e9}, BondPairing::paper_literal);
  EXPECT_NEAR(lit.EI_Nm2 / r.EI_Nm2, 2 * 4.67 / 9.48, 1e-12);
}

TEST(BondBeamMapping, InverseRoundTripsBothPairings) {
  const auto b = ring(16, 1.67e-3, 1.0e-3, 1.5e-3);
  for (auto p : {BondPairing::potyondy_cundall, BondPairing::paper_literal}) {
    const BondStiffness k{7.1e9, 2.3e9};
    const auto r = beam_rigidities(b, k, p);
    const auto back = bond_stiffness_for(b, r.EI_Nm2, r.GA_N, p);
    EXPECT_NEAR(back.normal_per_area_N_per_m3 / k.normal_per_area_N_per_m3, 1.0, 1e-12);
    EXPECT_NEAR(back.shear_per_area_N_per_m3 / k.shear_per_area_N_per_m3, 1.0, 1e-12);
  }
  InterfaceBonds axis{{Eigen::Vector2d::Zero()}, 1e-3, 1e-3};
  EXPECT_THROW(bond_stiffness_for(axis, 1.0, 1.0, BondPairing::paper_literal), std::invalid_argument);
  EXPECT_THROW(bond_pairing_from_name("pfc"), std::invalid_argument);
}

TEST(DiscreteChain, SphereChainHasTheOneMinusQuarterMSquaredFactor) {
  // Spheres at i l (i = -m..m), load on the centre sphere, supports at the end spheres: joints at
  // bond mid-points.  Field notes: delta = F L^3/(48 EI)(1 - 1/(4 m^2)) + F L/(4 GA).
  const double l = 1e-3, kb = 2.0, ks = 3e4;
  for (int m : {2, 5, 20}) {
    std::vector<double> joints;
    for (int i = -m; i < m; ++i) joints.push_back((i + 0.5) * l);
    const double L = 2 * m * l, EI = kb * l, GA = ks * l;
    const double expected = L * L * L / (48 * EI) * (1 - 1.0 / (4.0 * m * m)) + L / (4 * GA);
    const double got = discrete_chain_compliance(joints, L, {0, ks, kb, 0});
    EXPECT_NEAR(got / expected, 1.0, 1e-12) << m;
  }
}

TEST(DiscreteChain, ConvergesToTheContinuumAtSecondOrder) {
  const double L = 71e-3, EI = 0.02, GA = 1e4;
  double previous_error = 0;
  for (int units : {20, 40, 80, 160}) {
    const double h = 2 * L / units;  // straw twice the span
    const auto joints = chain_joint_positions(units, h);
    const double c = discrete_chain_compliance(joints, L, {0, GA / h, EI / h, 0});
    const double continuum = L * L * L / (48 * EI) + L / (4 * GA);
    const double error = std::abs(c / continuum - 1);
    if (previous_error > 0) EXPECT_LT(error, 0.3 * previous_error) << units;
    previous_error = error;
  }
  EXPECT_LT(previous_error, 1e-3);
}
