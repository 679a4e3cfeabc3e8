#include "dem/straw/straw_builder.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace straw::dem {

std::vector<SphereShape> unit_spheres(const UnitGeometry& g) {
  std::vector<SphereShape> out;
  const double r = 0.5 * g.sphere_diameter_m, Rc = g.ring_radius();
  for (int l = 0; l < g.layers; ++l) {
    const double x = (l + 0.5) * g.height_m / g.layers - 0.5 * g.height_m;  // layer mid-planes
    for (int j = 0; j < g.spheres_per_ring; ++j) {
      const double th = 2.0 * std::numbers::pi * j / g.spheres_per_ring + l * g.layer_twist_rad + g.ring_rotation_rad;
      out.push_back({Vec3(x, Rc * std::cos(th), Rc * std::sin(th)), r});
    }
  }
  return out;
}

namespace {

double unit_centre_x(const UnitGeometry& g, int k) { return (k - 0.5 * (g.units - 1)) * g.height_m; }

/// One rigid clump per unit (axis, contact topologies), carrying the unit's spheres; returns each
/// sphere's unit.
std::vector<int> add_clumped_units(const std::vector<SphereShape>& shape, const UnionMassProperties& props,
                                   const UnitGeometry& g, StrawLayout& L, System& s) {
  std::vector<int> sphere_unit;
  const ClumpTemplate clump = make_clump(shape, L.density_kg_per_m3, props);
  for (int k = 0; k < g.units; ++k) {
    const double xk = unit_centre_x(g, k);
    RigidBody b;
    b.mass = clump.mass;
    b.principal_inertia = clump.principal_inertia;
    b.x = Vec3(xk, 0, 0) + clump.centre;
    b.q = clump.orientation;
    const int id = s.add_body(b);
    L.unit_bodies[k].push_back(id);
    L.unit_x.push_back(xk);
    for (const auto& sp : clump.spheres) {
      s.add_sphere(id, sp.centre, sp.radius);
      sphere_unit.push_back(k);
    }
  }
  return sphere_unit;
}

/// Every sphere its own body (the fully bonded wall); returns each sphere's unit.
std::vector<int> add_sphere_units(const std::vector<SphereShape>& shape, const UnitGeometry& g, StrawLayout& L,
                                  System& s) {
  std::vector<int> sphere_unit;
  const double r = L.sphere_radius_m;
  const double m_sphere = L.unit_mass_kg / static_cast<int>(shape.size());
  for (int k = 0; k < g.units; ++k) {
    const double xk = unit_centre_x(g, k);
    L.unit_x.push_back(xk);
    for (const auto& sp : shape) {
      RigidBody b;
      b.mass = m_sphere;
      b.principal_inertia = Vec3::Constant(0.4 * m_sphere * r * r);
      b.x = Vec3(xk, 0, 0) + sp.centre;
      const int id = s.add_body(b);
      L.unit_bodies[k].push_back(id);
      s.add_sphere(id, Vec3::Zero(), r);
      sphere_unit.push_back(k);
    }
  }
  return sphere_unit;
}

/// The lowest and highest sphere surface of the straw.
void set_vertical_extent(StrawLayout& L, const System& s) {
  L.z_bottom = 1e300;
  L.z_top = -1e300;
  for (std::size_t i = 0; i < s.spheres.size(); ++i) {
    const Vec3 c = s.sphere_position(static_cast<int>(i));
    L.z_bottom = std::min(L.z_bottom, c.z() - s.spheres[i].radius);
    L.z_top = std::max(L.z_top, c.z() + s.spheres[i].radius);
  }
}

/// Per-sphere bonds, formed like EDEM's: every pair closer than twice the contact radius, between
/// neighbouring units (and inside a unit for the fully bonded wall).
void bond_spheres(const StrawModel& m, const std::vector<int>& sphere_unit, StrawLayout& L, System& s) {
  const double reach = 2.0 * m.bond_contact_radius_m;
  std::vector<Vec3> x;
  std::vector<double> rad;
  for (std::size_t i = 0; i < s.spheres.size(); ++i) {
    x.push_back(s.sphere_position(static_cast<int>(i)));
    rad.push_back(0.5 * reach);
  }
  const bool fully = m.topology == Topology::fully_bonded;
  if (fully) L.bonds_inside_unit.assign(m.unit.units, 0);
  auto accept = [&](int i, int j) {
    const int ui = sphere_unit[i], uj = sphere_unit[j];
    if (s.spheres[i].body == s.spheres[j].body) return false;
    return std::abs(ui - uj) == 1 || (fully && ui == uj);
  };
  std::vector<std::pair<int, int>> pairs;
  LinkedCells cells;
  cells.find_pairs(x, rad, 0.0, reach, accept, pairs);
  for (const auto& [i, j] : pairs) {
    const int ui = sphere_unit[i], uj = sphere_unit[j];
    const int tag = std::min(ui, uj);
    s.bonds.add(s.spheres[i].body, s.spheres[j].body, s.spheres[i].local, s.spheres[j].local, s.bodies,
                ui == uj ? -1 - ui : tag);
    if (ui == uj)
      ++L.bonds_inside_unit[ui];
    else
      ++L.bonds_per_interface[tag];
  }
}

}  // namespace

StrawLayout build_straw(const StrawModel& m, const BondParameters& bond, double mass_per_length, System& s) {
  const UnitGeometry& g = m.unit;
  StrawLayout L;
  const std::vector<SphereShape> shape = unit_spheres(g);
  L.sphere_radius_m = 0.5 * g.sphere_diameter_m;
  L.length_m = g.units * g.height_m;
  // Eq. 8: rho = m l / v, with v the volume of the unit's sphere union.
  const UnionMassProperties props = union_mass_properties(shape, m.mass_integration_columns);
  L.unit_volume_m3 = props.volume;
  L.unit_mass_kg = mass_per_length * g.height_m;
  L.density_kg_per_m3 = L.unit_mass_kg / props.volume;
  s.bond_law.emplace(bond, m.pairing);

  L.unit_bodies.resize(g.units);
  const std::vector<int> sphere_unit = m.topology != Topology::fully_bonded ? add_clumped_units(shape, props, g, L, s)
                                                                            : add_sphere_units(shape, g, L, s);
  set_vertical_extent(L, s);

  L.bonds_per_interface.assign(std::max(0, g.units - 1), 0);
  if (m.topology == Topology::axis) {  // one bond on the axis between neighbouring units
    for (int k = 0; k + 1 < g.units; ++k) {
      s.bonds.add(L.unit_bodies[k][0], L.unit_bodies[k + 1][0], Vec3::Zero(), Vec3::Zero(), s.bodies, k);
      ++L.bonds_per_interface[k];
    }
    return L;
  }
  bond_spheres(m, sphere_unit, L, s);
  return L;
}

}  // namespace straw::dem
