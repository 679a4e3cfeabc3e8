// What beam a bond network should behave like: rigid units of pitch h joined across each
// interface by bonds at section positions (y_i, z_i) give (bonds along the axis)
//   EI_eff = h sum_i (k_n A z_i^2 + k_bend),   GA_eff = h sum_i k_s A   (bending about y);
// an inclined bond contributes its stiffness projected on x (stretch) and on z (slip).
// Used to predict the slope of the bending test and compare it with the run.
#pragma once

#include "dem/straw/straw_builder.h"

namespace straw::dem {

struct NetworkBeam {
  double EI_N_m2 = 0;
  double GA_N = 0;
  int interface = -1;  // which interface was evaluated (the middle one)
  /// Midspan slope F / S of a simply supported beam of span L: 1 / (L^3/(48 EI) + L/(4 GA)).
  double slope_N_per_m(double span_m) const;
};

/// Evaluated on the middle interface of a clumped straw (axis or contact topology).
NetworkBeam network_beam(const System& s, const StrawLayout& layout, double unit_height_m);

}  // namespace straw::dem
