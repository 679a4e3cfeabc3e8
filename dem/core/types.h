// Small fixed-size Eigen types used throughout the engine.  SI units everywhere.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace straw::dem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

/// Rotate v by the rotation that takes unit vector a onto unit vector b along the shortest arc
/// (Rodrigues with k = a x b, |k| = sin, so (1 - cos)/sin^2 = 1/(1 + cos)).  Exact, no trigonometry.
inline Vec3 rotate_shortest_arc(const Vec3& v, const Vec3& a, const Vec3& b) {
  const Vec3 k = a.cross(b);
  const double c = a.dot(b);
  if (c <= -0.999999) return -v;  // half turn: no unique arc; cannot happen within one step
  return c * v + k.cross(v) + k * (k.dot(v) / (1.0 + c));
}

/// Rotate v about the unit axis n by the Cayley rotation of angle ~phi (exactly orthogonal; the angle
/// is 2 atan(phi/2) = phi - phi^3/12 + ..., exact to second order, which is all one step needs).
inline Vec3 rotate_cayley(const Vec3& v, const Vec3& n, double phi) {
  const Vec3 a = 0.5 * phi * n;
  const Vec3 av = a.cross(v);
  return v + (2.0 / (1.0 + a.squaredNorm())) * (av + a.cross(av));
}

}  // namespace straw::dem
