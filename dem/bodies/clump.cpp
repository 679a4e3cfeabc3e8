#include "dem/bodies/clump.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace straw::dem {

UnionMassProperties union_mass_properties(const std::vector<SphereShape>& spheres, int columns) {
  if (spheres.empty()) throw std::invalid_argument("union_mass_properties: no spheres");
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& s : spheres) {
    if (!(s.radius > 0)) throw std::invalid_argument("union_mass_properties: radius must be > 0");
    lo = lo.cwiseMin(s.centre - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(s.centre + Vec3::Constant(s.radius));
  }
  const double h = std::max(hi.x() - lo.x(), hi.y() - lo.y()) / columns;
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / h));
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / h));
  // Raw moments: m0 = V, m1 = int r, m2 = int r r^T (about the origin).
  double m0 = 0;
  Vec3 m1 = Vec3::Zero();
  Mat3 m2 = Mat3::Zero();
  // Each sphere covers a contiguous run of columns in a row: the intervals are binned to the
  // columns they may cover (then tested exactly), so a column sees only its 2-4 spheres, not all.
  std::vector<std::vector<std::pair<double, double>>> row(ny);
  for (int i = 0; i < nx; ++i) {
    const double x = lo.x() + (i + 0.5) * h;
    for (auto& column : row) column.clear();
    for (const auto& s : spheres) {
      const double dx2 = (x - s.centre.x()) * (x - s.centre.x());
      if (!(dx2 < s.radius * s.radius)) continue;
      const double half = std::sqrt(s.radius * s.radius - dx2);
      const int j0 = std::max(0, static_cast<int>(std::floor((s.centre.y() - half - lo.y()) / h - 0.5)) - 1);
      const int j1 = std::min(ny - 1, static_cast<int>(std::ceil((s.centre.y() + half - lo.y()) / h - 0.5)) + 1);
      for (int j = j0; j <= j1; ++j) {
        const double y = lo.y() + (j + 0.5) * h;
        const double d2 = dx2 + (y - s.centre.y()) * (y - s.centre.y());
        if (d2 < s.radius * s.radius) {
          const double hz = std::sqrt(s.radius * s.radius - d2);
          row[j].emplace_back(s.centre.z() - hz, s.centre.z() + hz);
        }
      }
    }
    for (int j = 0; j < ny; ++j) {
      const double y = lo.y() + (j + 0.5) * h;
      std::vector<std::pair<double, double>>& iv = row[j];
      if (iv.empty()) continue;
      std::sort(iv.begin(), iv.end());
      double I0 = 0, I1 = 0, I2 = 0;  // int dz, int z dz, int z^2 dz over the union
      double a = iv[0].first, b = iv[0].second;
      auto flush = [&](double za, double zb) {
        I0 += zb - za;
        I1 += 0.5 * (zb * zb - za * za);
        I2 += (zb * zb * zb - za * za * za) / 3.0;
      };
      for (std::size_t k = 1; k < iv.size(); ++k) {
        if (iv[k].first > b) {
          flush(a, b);
          a = iv[k].first;
          b = iv[k].second;
        } else {
          b = std::max(b, iv[k].second);
        }
      }
      flush(a, b);
      const double dA = h * h;
      m0 += dA * I0;
      m1 += dA * Vec3(x * I0, y * I0, I1);
      m2(0, 0) += dA * x * x * I0;
      m2(1, 1) += dA * y * y * I0;
      m2(2, 2) += dA * I2;
      m2(0, 1) += dA * x * y * I0;
      m2(0, 2) += dA * x * I1;
      m2(1, 2) += dA * y * I1;
    }
  }
  m2(1, 0) = m2(0, 1);
  m2(2, 0) = m2(0, 2);
  m2(2, 1) = m2(1, 2);
  UnionMassProperties p;
  p.volume = m0;
  p.centroid = m1 / m0;
  const Mat3 second = m2 - m0 * p.centroid * p.centroid.transpose();  // about the centroid
  p.inertia_per_density = second.trace() * Mat3::Identity() - second;    // I = int (r.r 1 - r r^T)
  return p;
}

ClumpTemplate make_clump(const std::vector<SphereShape>& spheres, double density, int columns) {
  return make_clump(spheres, density, union_mass_properties(spheres, columns));
}

ClumpTemplate make_clump(const std::vector<SphereShape>& spheres, double density, const UnionMassProperties& p) {
  ClumpTemplate c;
  c.volume = p.volume;
  c.mass = density * p.volume;
  c.centre = p.centroid;
  Eigen::SelfAdjointEigenSolver<Mat3> eig(density * p.inertia_per_density);
  Mat3 axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a proper rotation
  c.principal_inertia = eig.eigenvalues();
  c.orientation = Quat(axes);
  for (const auto& s : spheres) c.spheres.push_back({axes.transpose() * (s.centre - p.centroid), s.radius});
  return c;
}

}  // namespace straw::dem
