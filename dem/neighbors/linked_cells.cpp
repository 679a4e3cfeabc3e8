#include "dem/neighbors/linked_cells.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace straw::dem {

void LinkedCells::find_pairs(const std::vector<Vec3>& x, const std::vector<double>& r, double margin,
                             double cell_size, const std::function<bool(int, int)>& accept,
                             std::vector<std::pair<int, int>>& pairs) {
  pairs.clear();
  const int n = static_cast<int>(x.size());
  if (n < 2) return;
  double r_max = 0;
  Vec3 lo = x[0], hi = x[0];
  for (int i = 0; i < n; ++i) {
    r_max = std::max(r_max, r[i]);
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
  }
  const double h = std::max(cell_size, 2 * r_max + margin);
  Eigen::Vector3i dims;
  for (int k = 0; k < 3; ++k) dims[k] = std::max(1, static_cast<int>(std::floor((hi[k] - lo[k]) / h)) + 1);
  const long n_cells = static_cast<long>(dims[0]) * dims[1] * dims[2];
  // Particles spread far apart only after a numerical blow-up: say so instead of allocating a huge grid.
  if (n_cells > 64L * n + 1000000L)
    throw std::runtime_error("linked cells: particles spread over " + std::to_string(n_cells) +
                             " cells for " + std::to_string(n) + " spheres (numerical blow-up?)");
  head_.assign(n_cells, -1);
  next_.assign(n, -1);
  auto cell_of = [&](const Vec3& p) {
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k) c[k] = std::min(dims[k] - 1, static_cast<int>((p[k] - lo[k]) / h));
    return c;
  };
  auto index = [&](const Eigen::Vector3i& c) { return (static_cast<long>(c[2]) * dims[1] + c[1]) * dims[0] + c[0]; };
  for (int i = n - 1; i >= 0; --i) {  // reverse insertion: each cell lists ascending indices
    const long c = index(cell_of(x[i]));
    next_[i] = head_[c];
    head_[c] = i;
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3i c = cell_of(x[i]);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i o = c + Eigen::Vector3i(dx, dy, dz);
          if ((o.array() < 0).any() || (o.array() >= dims.array()).any()) continue;
          for (int j = head_[index(o)]; j >= 0; j = next_[j]) {
            if (j <= i) continue;
            const double reach = r[i] + r[j] + margin;
            if ((x[i] - x[j]).squaredNorm() < reach * reach && accept(i, j)) pairs.emplace_back(i, j);
          }
        }
  }
  std::sort(pairs.begin(), pairs.end());
}

}  // namespace straw::dem
