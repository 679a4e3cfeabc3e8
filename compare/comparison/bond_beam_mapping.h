// Bond networks as beams: the closed-form stiffness of a chain of rigid straw units joined by
// parallel bonds, and its inverse (the bond stiffnesses that give a tube's E and G).
//
// A chain of rigid units of pitch h, each interface carrying N_b bonds of disk radius R_b at
// section positions (y_i, z_i), behaves as a beam with (Potyondy & Cundall 2004 pairing)
//   EI = h k_nb (A_b sum z_i^2 + N_b I_b),   GA = h k_tb N_b A_b,
//   GJ = h k_tb (A_b sum r_i^2 + N_b J_b),   EA = h k_nb N_b A_b,
// with A_b = pi R_b^2 (Eq. 2), J_b = pi R_b^4 / 2 (Eq. 3), I_b = J_b / 2.  The paper's literal
// Eq. 1 drives bending by k_tb J and twist by k_nb J instead; both pairings are selectable.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace straw::comparison {

enum class BondPairing {
  potyondy_cundall,  // bending by k_nb I, twist by k_tb J (PFC, EDEM API example, LIGGGHTS)
  paper_literal      // Eq. 1 as printed: bending by k_tb J, twist by k_nb J
};
BondPairing bond_pairing_from_name(const std::string& name);  // throws std::invalid_argument

/// The bonds of one interface between two neighbouring units.
struct InterfaceBonds {
  std::vector<Eigen::Vector2d> positions_m;  // (y, z) in the cross-section; z is the bending lever
  double disk_radius_m = 0;                  // R_b
  double pitch_m = 0;                        // h: axial distance between interfaces
};

struct BondStiffness {
  double normal_per_area_N_per_m3 = 0;  // k_nb
  double shear_per_area_N_per_m3 = 0;   // k_tb
};

/// Spring constants of one interface (sums over its bonds).
struct InterfaceSprings {
  double axial_N_per_m;         // k_nb N_b A_b
  double shear_N_per_m;         // k_tb N_b A_b
  double bending_Nm_per_rad;    // per the pairing
  double twist_Nm_per_rad;      // per the pairing
};
InterfaceSprings interface_springs(const InterfaceBonds& bonds, const BondStiffness& k,
                                   BondPairing pairing);

/// Effective beam rigidities of the chain.
struct BeamRigidities {
  double EA_N;
  double GA_N;    // shear rigidity (no shear coefficient: the chain's own)
  double EI_Nm2;
  double GJ_Nm2;
};
BeamRigidities beam_rigidities(const InterfaceBonds& bonds, const BondStiffness& k,
                               BondPairing pairing);

/// Inverse: the k_nb that gives bending rigidity EI, and the k_tb that gives shear rigidity GA.
/// Under the literal pairing EI depends on both; then k_tb is fixed first from GA.
BondStiffness bond_stiffness_for(const InterfaceBonds& bonds, double EI_Nm2, double GA_N,
                                 BondPairing pairing);

/// Midspan deflection per unit load (m/N) of a simply supported chain of rigid units whose joints
/// sit at axial positions `joint_positions_m` (measured from midspan), span L, central load:
/// rotational springs give sum_j (a_j/2)^2 / k_b and shear springs sum_j 1/(4 k_s), over the joints
/// inside the span (a_j = distance of joint j from its nearer support).  Unit-load method.
double discrete_chain_compliance(const std::vector<double>& joint_positions_m, double span_m,
                                 const InterfaceSprings& springs);

/// Joints of a straw of `units` units of pitch h centred on midspan.
std::vector<double> chain_joint_positions(int units, double pitch_m);

}  // namespace straw::comparison
