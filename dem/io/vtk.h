// ParaView snapshots of a DEM run, in VTK's XML formats: per snapshot a PolyData file of the spheres
// (points with radius, body and velocity) and one of the bonds (lines between their anchors with
// their loads), and one `.pvd` collection listing every snapshot with its time, so that ParaView
// opens the whole run as one time series (the FE tube writes `tube_0000.pvtu` the same way).
//
// Files, in the run's `vtk/` folder:
//   dem.pvd                       the collection: <DataSet timestep="t_s" part="0|1" file=.../>
//   particles_NNNN.vtp            part 0: spheres (Verts), point data radius_m, body, velocity_m_per_s
//   bonds_NNNN.vtp                part 1: bonds (Lines), cell data normal_force_N (+ tension),
//                                 shear_force_N, bending_moment_N_m, twist_moment_N_m, force_N and
//                                 moment_N_m (world vectors, on body b), broken (0/1), interface
//   walls_NNNN.vtp                part 2: the supports and the indenter (Polys: quads, the cylinder
//                                 as 32 facets), cell data wall (index), force_N (the spheres' total
//                                 force on that wall), velocity_m_per_s; drawn over the spheres' reach
// The .pvd is rewritten (atomically) after every snapshot: a run stopped early leaves a valid one.
#pragma once

#include <string>
#include <vector>

#include "dem/system.h"

namespace straw::dem {

void write_vtp_particles(const std::string& path, const System& s);
void write_vtp_bonds(const std::string& path, const System& s);
void write_vtp_walls(const std::string& path, const System& s);

/// The snapshots of one run and their collection file.
class ParaViewSeries {
 public:
  static constexpr const char* collection_name = "dem.pvd";
  explicit ParaViewSeries(std::string dir);  // creates `dir`
  /// Write the system's state as the next snapshot at time `time_s` (bond loads must be current:
  /// sync_bond_loads).
  void write(const System& s, double time_s);
  int snapshots() const { return static_cast<int>(times_s_.size()); }
  std::string collection_path() const { return dir_ + "/" + collection_name; }

 private:
  std::string dir_;
  std::vector<double> times_s_;
};

}  // namespace straw::dem
