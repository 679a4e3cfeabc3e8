#include "dem/bodies/rigid_body.h"

#include <cmath>

namespace straw::dem {

namespace {
double sign(double v) { return (v > 0) - (v < 0); }
}  // namespace

void RigidBody::set_angular_velocity(const Vec3& w_world) {
  const Mat3 R = rotation();
  L = R * principal_inertia.cwiseProduct(R.transpose() * w_world);
  w = w_world;
}

double RigidBody::kinetic_energy() const { return 0.5 * mass * v.squaredNorm() + 0.5 * w.dot(L); }

void apply_local_damping(const RigidBody& b, double alpha, Vec3& force, Vec3& torque) {
  for (int i = 0; i < 3; ++i) {
    force[i] -= alpha * std::abs(force[i]) * sign(b.v[i]);
    torque[i] -= alpha * std::abs(torque[i]) * sign(b.w[i]);
  }
}

void advance(RigidBody& b, const Vec3& force, const Vec3& torque, double dt) {
  if (!b.fixed_translation) {
    b.v += (dt / b.mass) * force;
    b.x += dt * b.v;
  }
  if (!b.fixed_rotation) {
    b.L += dt * torque;
    // Implicit midpoint for the orientation: omega from L at the predicted mid-step orientation.
    const Vec3 w0 = b.angular_velocity(b.q, b.L);
    // (q_mid only rotates L back and forth: its norm, 1 to rounding, cancels; no normalisation)
    const Quat q_mid = exp_rotation(0.5 * dt * w0) * b.q;
    b.w = b.angular_velocity(q_mid, b.L);
    b.q = (exp_rotation(dt * b.w) * b.q).normalized();
  }
}

[[gnu::flatten]] void advance_all(std::vector<RigidBody>& bodies, const std::vector<Vec3>& force,
                                  const std::vector<Vec3>& torque, double dt) {
  const std::size_t n = bodies.size();
  for (std::size_t i = 0; i < n; ++i) {  // translation, and omega from L at the start orientation
    RigidBody& b = bodies[i];
    if (!b.fixed_translation) {
      b.v += (dt / b.mass) * force[i];
      b.x += dt * b.v;
    }
    if (b.fixed_rotation) continue;
    b.L += dt * torque[i];
    b.w = b.angular_velocity(b.q, b.L);
  }
  for (RigidBody& b : bodies)  // omega at the predicted mid-step orientation
    if (!b.fixed_rotation) b.w = b.angular_velocity(exp_rotation(0.5 * dt * b.w) * b.q, b.L);
  for (RigidBody& b : bodies)
    if (!b.fixed_rotation) b.q = (exp_rotation(dt * b.w) * b.q).normalized();
}

}  // namespace straw::dem
