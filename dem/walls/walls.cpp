#include "dem/walls/walls.h"

#include <algorithm>
#include <limits>

namespace straw::dem {

Wall Wall::plane(std::string name, const Vec3& p, const Vec3& n) {
  Wall w;
  w.kind = Kind::plane;
  w.name = std::move(name);
  w.origin = p;
  w.normal = n.normalized();
  return w;
}

Wall Wall::strip(std::string name, const Vec3& p, const Vec3& n, const Vec3& along, double s0, double s1,
                 double edge_radius) {
  Wall w = plane(std::move(name), p, n);
  w.edge_radius = edge_radius;
  w.kind = Kind::strip;
  w.along = along.normalized();
  w.s_min = s0;
  w.s_max = s1;
  return w;
}

Wall Wall::cylinder(std::string name, const Vec3& p, const Vec3& axis, double radius) {
  Wall w;
  w.kind = Kind::cylinder;
  w.name = std::move(name);
  w.origin = p;
  w.along = axis.normalized();
  w.radius = radius;
  return w;
}

std::optional<WallContact> Wall::contact(const Vec3& c, double r) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const Vec3 d = c - origin;
  switch (kind) {
    case Kind::plane: {
      const double h = d.dot(normal);
      if (h >= r) return std::nullopt;
      return WallContact{r - h, normal, inf};
    }
    case Kind::strip: {
      const double h = d.dot(normal);
      if (h >= r || h < -r) return std::nullopt;  // far above, or below the strip altogether
      const double s = d.dot(along);
      if (s >= s_min && s <= s_max) return WallContact{r - h, normal, inf};
      // Beyond an edge: the rounded edge, a cylinder of radius edge_radius tangent to the face.
      const double s_edge = s < s_min ? s_min : s_max;
      const Vec3 axis_point = s_edge * along - edge_radius * normal;
      const Vec3 width = normal.cross(along);
      Vec3 radial = d - axis_point;
      radial -= radial.dot(width) * width;
      const double dist = radial.norm();
      if (dist >= r + edge_radius || dist <= 0) return std::nullopt;
      return WallContact{r + edge_radius - dist, radial / dist, edge_radius, width};
    }
    case Kind::cylinder: {
      const Vec3 radial = d - d.dot(along) * along;
      const double dist = radial.norm();
      if (dist >= r + radius || dist <= 0) return std::nullopt;
      return WallContact{r + radius - dist, radial / dist, radius, along};
    }
  }
  return std::nullopt;
}

}  // namespace straw::dem
