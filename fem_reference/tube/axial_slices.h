// The axial slices of the FE tube's coarse mesh (z >= 0, the quarter model), plain C++ so that the
// run's estimate (fem_reference/run_estimate.h) counts the same cells the mesh has.  Internal to
// fem_reference/.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "fem_reference/tube_bending.h"

namespace straw::fem {

/// Slice positions on [a, b] for a target cell size growing linearly (rate 0.5) from h_a at a and
/// h_b at b up to h_max: slices at equal increments of int dz / h(z).
inline std::vector<double> graded_slices(double a, double b, double h_a, double h_b, double h_max) {
  auto h = [&](double z) { return std::min({h_max, h_a + 0.5 * (z - a), h_b + 0.5 * (b - z)}); };
  const unsigned samples = 4000;
  std::vector<double> zs(samples + 1), cum(samples + 1, 0.0);
  for (unsigned i = 0; i <= samples; ++i) zs[i] = a + (b - a) * i / samples;
  for (unsigned i = 1; i <= samples; ++i)
    cum[i] = cum[i - 1] + 0.5 * (1.0 / h(zs[i - 1]) + 1.0 / h(zs[i])) * (zs[i] - zs[i - 1]);
  const unsigned n = std::max(1u, static_cast<unsigned>(std::ceil(cum.back() - 1e-9)));
  std::vector<double> out{a};
  unsigned j = 1;
  for (unsigned k = 1; k < n; ++k) {
    const double target = cum.back() * k / n;
    while (cum[j] < target) ++j;
    const double t = (target - cum[j - 1]) / (cum[j] - cum[j - 1]);
    out.push_back(zs[j - 1] + t * (zs[j] - zs[j - 1]));
  }
  out.push_back(b);
  return out;
}

/// Slices at the patch edges, the support edge (z = span/2) and the tube end (z = length/2): fine
/// (a quarter of [fem] axial_cell_mm) on the patches, graded to the coarse size between them.
inline std::vector<double> tube_axial_slices(const TubeCase& c) {
  const FemSettings& f = c.fem;
  const double half_length = c.specimen.length_m / 2.0, support_z = c.rig.span_m / 2.0;
  const double tolerance = 1e-9 * c.specimen.outer_diameter_m / 2.0;
  const double hc = f.axial_cell_m, hf = hc / 4.0;
  const double lp = f.load_patch_length_m / 2.0, sp = f.support_patch_length_m / 2.0;
  std::vector<std::array<double, 2>> segments = {{{0.0, lp}},
                                                  {{lp, support_z - sp}},
                                                  {{support_z - sp, support_z}},
                                                  {{support_z, support_z + sp}}};
  if (support_z + sp < half_length - tolerance) segments.push_back({{support_z + sp, half_length}});
  std::vector<double> slices{0.0};
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const auto [a, b] = segments[s];
    const bool patch = (s != 1 && s != 4);
    const std::vector<double> z =
        patch ? graded_slices(a, b, std::min(hf, b - a), std::min(hf, b - a), std::min(hf, b - a))
              : graded_slices(a, b, hf, s == 4 ? hc : hf, hc);
    slices.insert(slices.end(), z.begin() + 1, z.end());
  }
  return slices;
}

}  // namespace straw::fem
