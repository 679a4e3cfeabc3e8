// The compliance budget: each model's midspan compliance (deflection per unit load, m/N) split
// into bending, shear, local contact/indentation at the nose and supports, and rig effects, so
// that a disagreement between DEM, FE and beam theory is explained rather than just reported.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace straw::comparison {

struct ComplianceBudget {
  std::string model;             // "dem", "fem", "beam"
  double bending_m_per_N = 0;    // L^3/(48 EI) for the model's own EI
  double shear_m_per_N = 0;      // L/(4 k G A), or the chain's shear springs
  double local_m_per_N = 0;      // nose + support indentation: indenter-measured minus centreline
  double rig_m_per_N = 0;        // load train, support seating (0 for ideal rigs)
  double discreteness_m_per_N = 0;  // chain minus continuum (DEM only)
  double unexplained_m_per_N = 0;   // measured centreline compliance minus the parts above
  double centreline_m_per_N() const {
    return bending_m_per_N + shear_m_per_N + discreteness_m_per_N + unexplained_m_per_N;
  }
  double indenter_m_per_N() const { return centreline_m_per_N() + local_m_per_N + rig_m_per_N; }
  nlohmann::json to_json() const;  // mm/N and shares of the indenter total
  static ComplianceBudget from_json(const nlohmann::json& j);
};

}  // namespace straw::comparison
