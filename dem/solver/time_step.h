// Critical time steps: the Rayleigh-wave step of the contacts and the fastest bond modes.
#pragma once

#include "dem/system.h"

namespace straw::dem {

/// Rayleigh time step (EDEM, Li et al. 2005): pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_time_step(double radius, double density, const ElasticMaterial& m);

/// Contact limit of rigid bodies (clumps): the stiffest Hertz-Mindlin contact a sphere of the
/// system can form with a flat wall while carrying `force_N`, against the smallest effective mass a
/// body presents at a sphere's surface (1/m_eff = 1/m + |r|^2 / I_min, r the arm to the contact), with
/// the viscous damping's reduction of the central-difference limit, 2/omega (sqrt(1 + z^2) - z).
struct ContactStepEstimate {
  double omega_normal = 0;      // rad/s, sqrt(S_n / m_eff)
  double omega_tangential = 0;  // rad/s, sqrt(S_t / m_eff)
  double damping_ratio = 0;     // z of the contact's viscous damping
  double effective_mass_kg = 0;
  double critical_dt = 0;       // s
};
ContactStepEstimate contact_step_estimate(const System& s, const HertzMindlin& law, double force_N);
/// The same limit for a contact whose normal stiffness is S_n (tangential S_t) on that mass.
double contact_critical_dt(const HertzMindlin& law, double S_n, double S_t, double effective_mass_kg);

struct BondModeEstimate {
  double omega_max = 0;            // rad/s, fastest mode of the bonded bodies
  double omega_translational = 0;  // fastest mode with rotations locked (axial/shear)
  double omega_rotational = 0;     // fastest mode with translations locked (usually the fastest)
  double critical_dt() const;      // 2 / omega_max: central-difference stability limit
};

/// Density scaling (PFC's static-solution scaling, YADE's densityScaling): each body's inertial mass
/// and rotational inertia are raised, body by body and never lowered, so that by Gershgorin's bound
/// (its rows of the bond stiffness plus one contact of stiffness `contact_stiffness_N_per_m`) no
/// mode is faster than 2 / `critical_dt`.  Weight keeps the true mass (RigidBody::gravity_mass).
/// Changes the path to a static state, not the state.  Returns the largest factors applied.
struct DensityScaling {
  double mass_factor_max = 1;
  double inertia_factor_max = 1;
};
DensityScaling scale_inertia_for_time_step(System& s, double critical_dt, double contact_stiffness_N_per_m);

/// Largest eigenfrequency of the bond network linearised about the current state: power
/// iteration on M^-1/2 K M^-1/2, with K applied through the bond law's own Eq. 1 rates
/// (rigid bodies with their full inertia).  Deterministic start vector, fixed iteration count.
BondModeEstimate bond_mode_estimate(const System& s, int iterations = 200);
/// The same, on the interfaces of s as formed by form_bond_interfaces (formed once by the caller).
BondModeEstimate bond_mode_estimate(const System& s, const std::vector<BondInterface>& interfaces,
                                    int iterations = 200);

}  // namespace straw::dem
