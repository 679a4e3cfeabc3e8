#include "dem/solver/time_step.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace straw::dem {

double rayleigh_time_step(double R, double rho, const ElasticMaterial& m) {
  return std::numbers::pi * R * std::sqrt(rho / m.shear_modulus_Pa) / (0.1631 * m.poisson_ratio + 0.8766);
}

double contact_critical_dt(const HertzMindlin& law, double S_n, double S_t, double m_eff) {
  // EDEM's damping c = 2 sqrt(5/6) |beta| sqrt(S m) is a damping ratio z = sqrt(5/6) |beta|.
  const double z = std::sqrt(5.0 / 6.0) * std::abs(law.damping_ratio_beta());
  const double omega = std::sqrt(std::max(S_n, S_t) / m_eff);
  return omega > 0 ? 2.0 / omega * (std::sqrt(1.0 + z * z) - z) : std::numeric_limits<double>::infinity();
}

ContactStepEstimate contact_step_estimate(const System& s, const HertzMindlin& law, double force_N) {
  ContactStepEstimate e;
  e.damping_ratio = std::sqrt(5.0 / 6.0) * std::abs(law.damping_ratio_beta());
  double m_eff = std::numeric_limits<double>::infinity(), r_min = std::numeric_limits<double>::infinity();
  for (const auto& sp : s.spheres) {
    const RigidBody& b = s.bodies[sp.body];
    const double arm = sp.local.norm() + sp.radius;
    const double inv_m = 1.0 / b.mass + arm * arm / b.principal_inertia.minCoeff();
    m_eff = std::min(m_eff, 1.0 / inv_m);
    r_min = std::min(r_min, sp.radius);
  }
  if (!std::isfinite(m_eff) || !(force_N > 0)) {
    e.critical_dt = std::numeric_limits<double>::infinity();
    return e;
  }
  // Hertz against a flat wall (R* = r: the stiffest at a given force): F = 4/3 E* sqrt(R) d^3/2.
  const double E = law.effective_youngs_modulus();
  const double overlap = std::pow(0.75 * force_N / (E * std::sqrt(r_min)), 2.0 / 3.0);
  const double S_n = law.normal_stiffness(overlap, r_min), S_t = law.tangential_stiffness(overlap, r_min);
  e.effective_mass_kg = m_eff;
  e.omega_normal = std::sqrt(S_n / m_eff);
  e.omega_tangential = std::sqrt(S_t / m_eff);
  e.critical_dt = contact_critical_dt(law, S_n, S_t, m_eff);
  return e;
}

DensityScaling scale_inertia_for_time_step(System& s, double critical_dt, double contact_stiffness) {
  const std::size_t nb = s.bodies.size();
  std::vector<Vec6> rows(nb, Vec6::Zero());  // Gershgorin row sums of |K| per body DOF
  std::vector<double> reach(nb, 0.0);        // largest sphere arm (contact lever)
  for (const auto& sp : s.spheres) reach[sp.body] = std::max(reach[sp.body], sp.local.norm() + sp.radius);
  if (s.bond_law) {
    std::vector<Mat3> R(nb);
    for (std::size_t i = 0; i < nb; ++i) R[i] = s.bodies[i].rotation();
    for (const BondInterface& f : form_bond_interfaces(s.bonds, *s.bond_law, s.bodies)) {
      const Vec3 c = interface_centre(f, s.bodies, R);
      Eigen::Matrix<double, 6, 12> G = Eigen::Matrix<double, 6, 12>::Zero();
      G.block<3, 3>(0, 0) = -Mat3::Identity();
      G.block<3, 3>(0, 3) = skew(c - s.bodies[f.body_a].x);
      G.block<3, 3>(0, 6) = Mat3::Identity();
      G.block<3, 3>(0, 9) = -skew(c - s.bodies[f.body_b].x);
      G.block<3, 3>(3, 3) = -Mat3::Identity();
      G.block<3, 3>(3, 9) = Mat3::Identity();
      const Eigen::Matrix<double, 12, 12> K = (G.transpose() * f.stiffness * G).cwiseAbs();
      rows[f.body_a] += K.topRows<6>().rowwise().sum();
      rows[f.body_b] += K.bottomRows<6>().rowwise().sum();
    }
  }
  DensityScaling d;
  const double w2 = 4.0 / (critical_dt * critical_dt);  // the fastest allowed omega^2
  for (std::size_t i = 0; i < nb; ++i) {
    RigidBody& b = s.bodies[i];
    const double k_t = rows[i].head<3>().maxCoeff() + contact_stiffness;
    const double k_r = rows[i].tail<3>().maxCoeff() + contact_stiffness * reach[i] * reach[i];
    const double mass_factor = std::max(1.0, k_t / w2 / b.mass);
    const double inertia_factor = std::max(1.0, k_r / w2 / b.principal_inertia.minCoeff());
    if (mass_factor > 1) {
      if (b.gravity_mass == 0) b.gravity_mass = b.mass;
      b.mass *= mass_factor;
    }
    b.principal_inertia *= inertia_factor;
    b.L = b.rotation() * b.principal_inertia.cwiseProduct(b.rotation().transpose() * b.w);
    d.mass_factor_max = std::max(d.mass_factor_max, mass_factor);
    d.inertia_factor_max = std::max(d.inertia_factor_max, inertia_factor);
  }
  return d;
}

double BondModeEstimate::critical_dt() const {
  return omega_max > 0 ? 2.0 / omega_max : std::numeric_limits<double>::infinity();
}

namespace {

/// omega_max by power iteration; `use_v` / `use_w` select the translational / rotational DOFs.
double power_iteration(const System& s, const std::vector<BondInterface>& interfaces, bool use_v, bool use_w,
                       int iterations) {
  const std::size_t nb = s.bodies.size();
  std::vector<Mat3> Minv_sqrt_w(nb);  // world-frame inverse square root of the inertia tensor
  std::vector<double> minv_sqrt(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    const auto& b = s.bodies[i];
    const Mat3 R = b.rotation();
    Minv_sqrt_w[i] = (b.fixed_rotation || !use_w)
                         ? Mat3::Zero()
                         : Mat3(R * b.principal_inertia.cwiseInverse().cwiseSqrt().asDiagonal() * R.transpose());
    minv_sqrt[i] = (b.fixed_translation || !use_v) ? 0.0 : 1.0 / std::sqrt(b.mass);
  }
  std::vector<Mat3> R(nb);
  for (std::size_t i = 0; i < nb; ++i) R[i] = s.bodies[i].rotation();
  std::vector<Vec3> xv(nb), xw(nb), fv(nb), fw(nb);
  unsigned long long seed = 12345;  // deterministic pseudo-random start
  auto rnd = [&]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0 - 0.5;
  };
  for (std::size_t i = 0; i < nb; ++i) {
    xv[i] = Vec3(rnd(), rnd(), rnd());
    xw[i] = Vec3(rnd(), rnd(), rnd());
  }
  double lambda = 0;
  for (int it = 0; it < iterations; ++it) {
    double norm2 = 0;
    for (std::size_t i = 0; i < nb; ++i) {
      xv[i] *= minv_sqrt[i] > 0 ? 1.0 : 0.0;
      if (Minv_sqrt_w[i].isZero()) xw[i].setZero();
      norm2 += xv[i].squaredNorm() + xw[i].squaredNorm();
    }
    if (norm2 <= 0) return 0;
    const double inv = 1.0 / std::sqrt(norm2);
    for (std::size_t i = 0; i < nb; ++i) {
      xv[i] *= inv;
      xw[i] *= inv;
      fv[i].setZero();
      fw[i].setZero();
    }
    // y = M^-1/2 x (velocities), f = K y summed interface by interface (each interface is the exact
    // sum of its bonds' Eq. 1 rates, bond/bond_interface.h), x' = M^-1/2 (K y).
    for (const BondInterface& f : interfaces) {
      const int a = f.body_a, b = f.body_b;
      const Vec3 c = interface_centre(f, s.bodies, R);
      const Vec3 ra = c - s.bodies[a].x, rb = c - s.bodies[b].x;
      const Mat3 Rf = f.frame.toRotationMatrix();
      const Vec3 va = minv_sqrt[a] * xv[a], vb = minv_sqrt[b] * xv[b];
      const Vec3 wa = Minv_sqrt_w[a] * xw[a], wb = Minv_sqrt_w[b] * xw[b];
      Vec6 rel;
      rel << Rf.transpose() * ((vb + wb.cross(rb)) - (va + wa.cross(ra))), Rf.transpose() * (wb - wa);
      const Vec6 load = f.stiffness * rel;  // -(F, M_c) per unit motion: the stiffness force
      const Vec3 F = Rf * load.head<3>(), M = Rf * load.tail<3>();
      fv[b] += F;
      fw[b] += rb.cross(F) + M;
      fv[a] -= F;
      fw[a] -= ra.cross(F) + M;
    }
    double rq = 0;
    for (std::size_t i = 0; i < nb; ++i) {
      fv[i] = minv_sqrt[i] * fv[i];
      fw[i] = Minv_sqrt_w[i] * fw[i];
      rq += xv[i].dot(fv[i]) + xw[i].dot(fw[i]);
    }
    lambda = std::max(lambda, rq);  // Rayleigh quotient: a lower bound that converges from below
    xv.swap(fv);
    xw.swap(fw);
  }
  return std::sqrt(std::max(lambda, 0.0));
}

}  // namespace

BondModeEstimate bond_mode_estimate(const System& s, int iterations) {
  if (!s.bond_law || s.bonds.size() == 0) return {};
  return bond_mode_estimate(s, form_bond_interfaces(s.bonds, *s.bond_law, s.bodies), iterations);
}

BondModeEstimate bond_mode_estimate(const System& s, const std::vector<BondInterface>& interfaces, int iterations) {
  BondModeEstimate e;
  if (!s.bond_law || s.bonds.size() == 0) return e;
  e.omega_max = power_iteration(s, interfaces, true, true, iterations);
  e.omega_translational = power_iteration(s, interfaces, true, false, iterations);
  e.omega_rotational = power_iteration(s, interfaces, false, true, iterations);
  return e;
}

}  // namespace straw::dem
