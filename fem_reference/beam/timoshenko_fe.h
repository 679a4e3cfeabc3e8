// A 1D Timoshenko beam finite element (deal.II) of the three-point bending test: deflection w and
// section rotation theta as independent fields, simply supported at +-L/2, overhangs a beyond the
// supports, a central point load F and a uniform line load q.  With w of degree p and theta of
// degree p - 1 (p >= 4) the exact solutions of both load cases (w cubic resp. quartic per segment)
// lie in the trial space, so Galerkin reproduces the closed forms of beam_theory.h to round-off:
// the check that the two agree is the point of this element.  No deal.II in this header.
#pragma once

namespace straw::beam {

struct TimoshenkoBeam {
  double span_m;
  double overhang_m;        // beyond each support (>= 0)
  double EI_N_m2;           // bending stiffness
  double kGA_N;             // shear stiffness k G A
};

struct TimoshenkoFeResult {
  double midspan_deflection_m;  // relative to the supports, positive in the load direction
  double support_rotation_rad;  // section rotation at the right support
  unsigned dofs;
};

/// Solve with `cells_per_segment` cells on each of the (up to) four segments between the ends,
/// the supports and midspan, and w of degree `degree`.
TimoshenkoFeResult solve_timoshenko_fe(const TimoshenkoBeam& beam, double point_load_N,
                                       double line_load_N_per_m, unsigned cells_per_segment = 2,
                                       unsigned degree = 4);

}  // namespace straw::beam
