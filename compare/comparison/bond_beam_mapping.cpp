#include "bond_beam_mapping.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace straw::comparison {

BondPairing bond_pairing_from_name(const std::string& name) {
  if (name == "potyondy_cundall") return BondPairing::potyondy_cundall;
  if (name == "paper_literal") return BondPairing::paper_literal;
  throw std::invalid_argument("unknown bond pairing '" + name +
                              "' (known: potyondy_cundall, paper_literal)");
}

namespace {
struct BondSections {
  double area;      // A_b = pi R^2, Eq. 2
  double polar;     // J_b = pi R^4 / 2, Eq. 3
  double bending;   // I_b = J_b / 2
  double sum_z2;    // sum of squared bending levers
  double sum_r2;    // sum of squared radial distances
  double count;
};
BondSections sections(const InterfaceBonds& b) {
  if (b.positions_m.empty() || !(b.disk_radius_m > 0) || !(b.pitch_m > 0))
    throw std::invalid_argument("bond-to-beam mapping needs >= 1 bond, R_b > 0 and pitch > 0");
  BondSections s{};
  const double R = b.disk_radius_m;
  s.area = std::numbers::pi * R * R;
  s.polar = 0.5 * std::numbers::pi * std::pow(R, 4);
  s.bending = 0.5 * s.polar;
  for (const auto& p : b.positions_m) {
    s.sum_z2 += p.y() * p.y();
    s.sum_r2 += p.squaredNorm();
  }
  s.count = static_cast<double>(b.positions_m.size());
  return s;
}
}  // namespace

InterfaceSprings interface_springs(const InterfaceBonds& b, const BondStiffness& k,
                                   BondPairing pairing) {
  const BondSections s = sections(b);
  const double kn = k.normal_per_area_N_per_m3, kt = k.shear_per_area_N_per_m3;
  InterfaceSprings out{};
  out.axial_N_per_m = kn * s.count * s.area;
  out.shear_N_per_m = kt * s.count * s.area;
  // Off-axis bonds resist bending through their axial springs (parallel-axis term).
  const double lever_bending = kn * s.area * s.sum_z2;
  const double lever_twist = kt * s.area * s.sum_r2;
  if (pairing == BondPairing::potyondy_cundall) {
    out.bending_Nm_per_rad = lever_bending + kn * s.count * s.bending;
    out.twist_Nm_per_rad = lever_twist + kt * s.count * s.polar;
  } else {
    out.bending_Nm_per_rad = lever_bending + kt * s.count * s.polar;
    out.twist_Nm_per_rad = lever_twist + kn * s.count * s.polar;
  }
  return out;
}

BeamRigidities beam_rigidities(const InterfaceBonds& b, const BondStiffness& k,
                               BondPairing pairing) {
  const InterfaceSprings s = interface_springs(b, k, pairing);
  const double h = b.pitch_m;
  return {h * s.axial_N_per_m, h * s.shear_N_per_m, h * s.bending_Nm_per_rad,
          h * s.twist_Nm_per_rad};
}

BondStiffness bond_stiffness_for(const InterfaceBonds& b, double EI, double GA,
                                 BondPairing pairing) {
  const BondSections s = sections(b);
  const double h = b.pitch_m;
  BondStiffness k;
  k.shear_per_area_N_per_m3 = GA / (h * s.count * s.area);
  if (pairing == BondPairing::potyondy_cundall) {
    k.normal_per_area_N_per_m3 = EI / (h * (s.area * s.sum_z2 + s.count * s.bending));
  } else {
    const double rest = EI / h - k.shear_per_area_N_per_m3 * s.count * s.polar;
    if (!(s.sum_z2 > 0) || rest <= 0)
      throw std::invalid_argument(
          "paper_literal pairing: the shear springs alone already exceed the target EI, or no bond "
          "is off-axis; no k_nb >= 0 reproduces it");
    k.normal_per_area_N_per_m3 = rest / (s.area * s.sum_z2);
  }
  return k;
}

double discrete_chain_compliance(const std::vector<double>& joints, double L,
                                 const InterfaceSprings& springs) {
  double bending = 0, shear = 0;
  for (double x : joints) {
    const double a = 0.5 * L - std::abs(x);  // distance from the nearer support
    if (a <= 0) continue;                    // overhang joints carry no moment
    bending += 0.25 * a * a;                 // M(x_j) m(x_j) / F with m = a/2
    shear += 0.25;                           // V v / F = (1/2)(1/2)
  }
  return bending / springs.bending_Nm_per_rad + shear / springs.shear_N_per_m;
}

std::vector<double> chain_joint_positions(int units, double h) {
  std::vector<double> x;
  for (int j = 1; j < units; ++j) x.push_back((j - 0.5 * units) * h);
  return x;
}

}  // namespace straw::comparison
