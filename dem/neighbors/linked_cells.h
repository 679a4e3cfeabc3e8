// Linked-cell neighbour search, O(N): spheres are binned into cubic cells of edge >= the largest
// interaction distance (the paper uses 3 sphere radii), and only the 27 surrounding cells are
// searched.  The pair list comes out sorted (i < j, lexicographic), so runs are deterministic.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "dem/core/types.h"

namespace straw::dem {

class LinkedCells {
 public:
  /// Pairs (i, j), i < j, with |x_i - x_j| < r_i + r_j + margin, for which accept(i, j) is true.
  /// `cell_size` must be >= 2 max(r) + margin; it is raised to that if smaller.
  void find_pairs(const std::vector<Vec3>& x, const std::vector<double>& r, double margin,
                  double cell_size, const std::function<bool(int, int)>& accept,
                  std::vector<std::pair<int, int>>& pairs);

 private:
  std::vector<int> head_, next_;
};

}  // namespace straw::dem
