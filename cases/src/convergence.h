// Discretisation error estimates from a sequence of solutions: observed order of convergence,
// Richardson extrapolation and the grid convergence index (Roache 1994; the three-grid procedure
// of Celik et al. 2008, J. Fluids Eng. 130:078001, which allows non-constant refinement ratios).
// Plain C++ (no deal.II): the FE h/p sequences, the DEM resolution, time-step and rate studies.
#pragma once

#include <string>
#include <vector>

namespace straw {

/// One solution of a sequence: representative cell size h (any unit, only ratios matter), the
/// value of the quantity, and bookkeeping.
struct ConvergencePoint {
  double h = 1;
  double value = 0;
  unsigned long dofs = 0;
  double wall_s = 0;
};

struct RichardsonEstimate {
  double observed_order = 0;  // p
  double extrapolated = 0;    // phi_ext (Richardson, from the two finest)
  double gci_fine = 0;        // GCI of the finest solution, relative (fraction of |phi_fine|)
  double gci_medium = 0;      // GCI of the medium solution, relative
  double asymptotic_ratio = 0;  // GCI_medium / (r^p GCI_fine): ~1 in the asymptotic range
  bool oscillatory = false;   // the two differences have opposite signs
  bool converged_exactly = false;  // the two finest values agree to round-off
  std::string note;
};

/// Three solutions (any order of h; sorted internally).  safety_factor 1.25 for three grids.
/// Throws std::invalid_argument on fewer than three distinct h.
RichardsonEstimate richardson_three_grids(std::vector<ConvergencePoint> points,
                                          double safety_factor = 1.25);

/// Observed order from consecutive errors against a known exact value: log(e_i/e_{i+1}) /
/// log(h_i/h_{i+1}) for each consecutive pair (sorted coarse to fine).
std::vector<double> observed_orders(std::vector<ConvergencePoint> points_with_errors);

/// A representative cell size from the number of unknowns of a 3D discretisation: N^(-1/3)
/// (Celik et al.), the h to use for p-sequences and non-nested meshes.
double h_from_dofs(unsigned long dofs);

}  // namespace straw
