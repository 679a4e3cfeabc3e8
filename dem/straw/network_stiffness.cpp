#include "network_stiffness.h"

#include <stdexcept>

#include "dem/dem_bending_test.h"

namespace straw::dem {

double NetworkBeam::slope_N_per_m(double L) const {
  double c = L * L * L / (48.0 * EI_N_m2);
  if (GA_N > 0) c += L / (4.0 * GA_N);
  return 1.0 / c;
}

NetworkBeam network_beam(const System& s, const StrawLayout& layout, double h) {
  NetworkBeam nb;
  if (!s.bond_law || layout.unit_x.size() < 2) return nb;
  const int k = static_cast<int>(layout.unit_x.size()) / 2 - 1;
  nb.interface = k;
  const auto& law = *s.bond_law;
  // Neutral axis: the centroid of the interface's bonds (the straw axis for a symmetric ring).
  double z0 = 0;
  int n = 0;
  for (std::size_t i = 0; i < s.bonds.size(); ++i) {
    if (s.bonds.tag[i] != k) continue;
    const Vec3 xa = s.bodies[s.bonds.body_a[i]].x + s.bodies[s.bonds.body_a[i]].rotation() * s.bonds.anchor_a[i];
    const Vec3 xb = s.bodies[s.bonds.body_b[i]].x + s.bodies[s.bonds.body_b[i]].rotation() * s.bonds.anchor_b[i];
    z0 += 0.5 * (xa + xb).z();
    ++n;
  }
  if (n == 0) return nb;
  z0 /= n;
  for (std::size_t i = 0; i < s.bonds.size(); ++i) {
    if (s.bonds.tag[i] != k) continue;
    const Vec3 xa = s.bodies[s.bonds.body_a[i]].x + s.bodies[s.bonds.body_a[i]].rotation() * s.bonds.anchor_a[i];
    const Vec3 xb = s.bodies[s.bonds.body_b[i]].x + s.bodies[s.bonds.body_b[i]].rotation() * s.bonds.anchor_b[i];
    const double z = 0.5 * (xa + xb).z() - z0;
    // An inclined bond (axis n) resists an axial (x) stretch with kn cos^2 + ks sin^2 and a
    // vertical (z) slip with ks (1 - n_z^2) + kn n_z^2.
    const Vec3 n = (xb - xa).normalized();
    const double kx = law.axial_stiffness() * n.x() * n.x() + law.shear_stiffness() * (1 - n.x() * n.x());
    const double kz = law.shear_stiffness() * (1 - n.z() * n.z()) + law.axial_stiffness() * n.z() * n.z();
    nb.EI_N_m2 += h * (kx * z * z + law.bending_stiffness());
    nb.GA_N += h * kz;
  }
  return nb;
}

InterfaceGeometry interface_geometry(const DemBendingCase& c) {
  if (c.model->topology == Topology::fully_bonded)
    throw std::invalid_argument("interface_geometry: the fully bonded wall has no rigid-unit interfaces");
  System s;
  const StrawLayout layout = build_straw(*c.model, c.bond, c.specimen.mass_per_length_kg_per_m, s);
  InterfaceGeometry g;
  g.pitch_m = c.model->unit.height_m;
  g.pairing = c.model->pairing == BondPairing::paper_literal ? "paper_literal" : "potyondy_cundall";
  g.topology = to_string(c.model->topology);
  const int k = static_cast<int>(layout.unit_x.size()) / 2 - 1;
  double y0 = 0, z0 = 0;
  for (std::size_t i = 0; i < s.bonds.size(); ++i) {
    if (s.bonds.tag[i] != k) continue;
    const Vec3 xa = s.bodies[s.bonds.body_a[i]].x + s.bodies[s.bonds.body_a[i]].rotation() * s.bonds.anchor_a[i];
    const Vec3 xb = s.bodies[s.bonds.body_b[i]].x + s.bodies[s.bonds.body_b[i]].rotation() * s.bonds.anchor_b[i];
    const Vec3 m = 0.5 * (xa + xb);
    g.positions_m.emplace_back(m.y(), m.z());
    y0 += m.y();
    z0 += m.z();
  }
  const double n = static_cast<double>(g.positions_m.size());
  for (auto& p : g.positions_m) {
    p.first -= y0 / n;
    p.second -= z0 / n;
  }
  return g;
}

}  // namespace straw::dem
