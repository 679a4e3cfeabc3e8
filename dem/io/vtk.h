// ParaView-readable snapshots (legacy VTK polydata, ASCII): spheres as points with radius, body
// and velocity; bonds as lines between their anchors with force and moment magnitudes.
#pragma once

#include <string>

#include "dem/system.h"

namespace straw::dem {

void write_vtk_particles(const std::string& path, const System& s);
void write_vtk_bonds(const std::string& path, const System& s);

}  // namespace straw::dem
