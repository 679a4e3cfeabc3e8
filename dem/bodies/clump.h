// Mass properties of a union of overlapping spheres (a multi-sphere clump).
//
// The union is integrated, not assumed: on a regular grid of columns parallel to z, each sphere
// cuts an exact interval [z_c - h, z_c + h]; the union of the intervals is integrated in closed
// form for 1, z and z^2, and the columns are summed with the midpoint rule in x and y.  Overlaps
// are therefore counted once.  Deterministic (fixed grid, fixed order).
#pragma once

#include <vector>

#include "dem/core/types.h"

namespace straw::dem {

struct SphereShape {
  Vec3 centre;
  double radius;
};

struct UnionMassProperties {
  double volume = 0;       // m^3
  Vec3 centroid = Vec3::Zero();
  Mat3 inertia_per_density = Mat3::Zero();  // about the centroid, for unit density (m^5)
};

/// `columns` is the number of grid columns along the longer of the x and y extents.
UnionMassProperties union_mass_properties(const std::vector<SphereShape>& spheres, int columns = 400);

/// A clump ready to become a rigid body: spheres expressed in its principal frame.
struct ClumpTemplate {
  double mass = 0;
  double volume = 0;
  Vec3 principal_inertia = Vec3::Zero();
  Quat orientation = Quat::Identity();    // principal frame -> the frame the spheres were given in
  Vec3 centre = Vec3::Zero();             // centroid in the given frame
  std::vector<SphereShape> spheres;       // centres relative to the centroid, principal frame
};

ClumpTemplate make_clump(const std::vector<SphereShape>& spheres, double density, int columns = 400);
/// The same from the union's mass properties already integrated (`union_mass_properties`).
ClumpTemplate make_clump(const std::vector<SphereShape>& spheres, double density, const UnionMassProperties& p);

}  // namespace straw::dem
