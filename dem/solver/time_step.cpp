#include "time_step.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace straw::dem {

double rayleigh_time_step(double R, double rho, const ElasticMaterial& m) {
  return std::numbers::pi * R * std::sqrt(rho / m.shear_modulus_Pa) / (0.1631 * m.poisson_ratio + 0.8766);
}

double BondModeEstimate::critical_dt() const {
  return omega_max > 0 ? 2.0 / omega_max : std::numeric_limits<double>::infinity();
}

namespace {

/// omega_max by power iteration; `use_v` / `use_w` select the translational / rotational DOFs.
double power_iteration(const System& s, bool use_v, bool use_w, int iterations) {
  const std::size_t nb = s.bodies.size();
  const auto& law = *s.bond_law;
  std::vector<Mat3> Minv_sqrt_w(nb);  // world-frame inverse square root of the inertia tensor
  std::vector<double> minv_sqrt(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    const auto& b = s.bodies[i];
    const Mat3 R = b.rotation();
    Minv_sqrt_w[i] = (b.fixed_rotation || !use_w) ? Mat3::Zero()
                                                  : Mat3(R * b.principal_inertia.cwiseInverse().cwiseSqrt().asDiagonal() * R.transpose());
    minv_sqrt[i] = (b.fixed_translation || !use_v) ? 0.0 : 1.0 / std::sqrt(b.mass);
  }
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
    // y = M^-1/2 x (velocities), f = -K y through the bond rates, x' = M^-1/2 (K y).
    for (std::size_t k = 0; k < s.bonds.size(); ++k) {
      if (s.bonds.broken[k]) continue;
      const int a = s.bonds.body_a[k], b = s.bonds.body_b[k];
      const auto& A = s.bodies[a];
      const auto& B = s.bodies[b];
      const Vec3 xa = A.x + A.rotation() * s.bonds.anchor_a[k];
      const Vec3 xb = B.x + B.rotation() * s.bonds.anchor_b[k];
      const Vec3 xc = 0.5 * (xa + xb), n = (xb - xa).normalized();
      const Vec3 ra = xc - A.x, rb = xc - B.x;
      const Vec3 va = minv_sqrt[a] * xv[a], vb = minv_sqrt[b] * xv[b];
      const Vec3 wa = Minv_sqrt_w[a] * xw[a], wb = Minv_sqrt_w[b] * xw[b];
      const BondRates r = bond_rates(law, n, (vb + wb.cross(rb)) - (va + wa.cross(ra)), wb - wa);
      fv[b] -= r.force_rate;
      fw[b] -= rb.cross(r.force_rate) + r.moment_rate;
      fv[a] += r.force_rate;
      fw[a] += ra.cross(r.force_rate) + r.moment_rate;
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
  BondModeEstimate e;
  if (!s.bond_law || s.bonds.size() == 0) return e;
  e.omega_max = power_iteration(s, true, true, iterations);
  e.omega_translational = power_iteration(s, true, false, iterations);
  e.omega_rotational = power_iteration(s, false, true, iterations);
  return e;
}

}  // namespace straw::dem
