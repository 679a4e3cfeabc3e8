#include "vtk.h"

#include <iomanip>
#include <sstream>

#include "results.h"

namespace straw::dem {

void write_vtk_particles(const std::string& path, const System& s) {
  std::ostringstream o;
  o << std::setprecision(9);
  const std::size_t n = s.spheres.size();
  o << "# vtk DataFile Version 3.0\nstraw dem particles t=" << s.time << " s\nASCII\nDATASET POLYDATA\n";
  o << "POINTS " << n << " double\n";
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = s.sphere_position(static_cast<int>(i));
    o << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  }
  o << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) o << "1 " << i << '\n';
  o << "POINT_DATA " << n << "\nSCALARS radius_m double 1\nLOOKUP_TABLE default\n";
  for (const auto& sp : s.spheres) o << sp.radius << '\n';
  o << "SCALARS body int 1\nLOOKUP_TABLE default\n";
  for (const auto& sp : s.spheres) o << sp.body << '\n';
  o << "VECTORS velocity_m_per_s double\n";
  for (const auto& sp : s.spheres) {
    const auto& b = s.bodies[sp.body];
    const Vec3 v = b.v + b.w.cross(b.rotation() * sp.local);
    o << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  }
  write_file_atomic(path, o.str());
}

void write_vtk_bonds(const std::string& path, const System& s) {
  std::ostringstream o;
  o << std::setprecision(9);
  const std::size_t n = s.bonds.size();
  o << "# vtk DataFile Version 3.0\nstraw dem bonds t=" << s.time << " s\nASCII\nDATASET POLYDATA\n";
  o << "POINTS " << 2 * n << " double\n";
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = s.bodies[s.bonds.body_a[i]];
    const auto& b = s.bodies[s.bonds.body_b[i]];
    const Vec3 xa = a.x + a.rotation() * s.bonds.anchor_a[i];
    const Vec3 xb = b.x + b.rotation() * s.bonds.anchor_b[i];
    o << xa.x() << ' ' << xa.y() << ' ' << xa.z() << '\n' << xb.x() << ' ' << xb.y() << ' ' << xb.z() << '\n';
  }
  o << "LINES " << n << ' ' << 3 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) o << "2 " << 2 * i << ' ' << 2 * i + 1 << '\n';
  o << "CELL_DATA " << n << "\nSCALARS force_N double 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o << s.bonds.force[i].norm() << '\n';
  o << "SCALARS moment_N_m double 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o << s.bonds.moment[i].norm() << '\n';
  o << "SCALARS broken int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o << int(s.bonds.broken[i]) << '\n';
  o << "SCALARS interface int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o << s.bonds.tag[i] << '\n';
  write_file_atomic(path, o.str());
}

}  // namespace straw::dem
