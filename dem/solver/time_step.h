// Critical time steps: the Rayleigh-wave step of the contacts and the fastest bond modes.
#pragma once

#include "dem/system.h"

namespace straw::dem {

/// Rayleigh time step (EDEM, Li et al. 2005): pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_time_step(double radius, double density, const ElasticMaterial& m);

struct BondModeEstimate {
  double omega_max = 0;            // rad/s, fastest mode of the bonded bodies
  double omega_translational = 0;  // fastest mode with rotations locked (axial/shear)
  double omega_rotational = 0;     // fastest mode with translations locked (usually the fastest)
  double critical_dt() const;      // 2 / omega_max: central-difference stability limit
};

/// Largest eigenfrequency of the bond network linearised about the current state: power
/// iteration on M^-1/2 K M^-1/2, with K applied through the bond law's own Eq. 1 rates
/// (rigid bodies with their full inertia).  Deterministic start vector, fixed iteration count.
BondModeEstimate bond_mode_estimate(const System& s, int iterations = 200);

}  // namespace straw::dem
