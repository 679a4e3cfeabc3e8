#include "compare/comparison/compliance_budget.h"

namespace straw::comparison {

nlohmann::json ComplianceBudget::to_json() const {
  const double total = indenter_m_per_N();
  auto share = [&](double c) { return total > 0 ? c / total : 0.0; };
  return {{"model", model},
          {"bending_mm_per_N", 1e3 * bending_m_per_N},
          {"shear_mm_per_N", 1e3 * shear_m_per_N},
          {"discreteness_mm_per_N", 1e3 * discreteness_m_per_N},
          {"unexplained_mm_per_N", 1e3 * unexplained_m_per_N},
          {"local_contact_mm_per_N", 1e3 * local_m_per_N},
          {"rig_mm_per_N", 1e3 * rig_m_per_N},
          {"centreline_mm_per_N", 1e3 * centreline_m_per_N()},
          {"indenter_mm_per_N", 1e3 * total},
          {"share_bending", share(bending_m_per_N)},
          {"share_shear", share(shear_m_per_N)},
          {"share_discreteness", share(discreteness_m_per_N)},
          {"share_unexplained", share(unexplained_m_per_N)},
          {"share_local_contact", share(local_m_per_N)},
          {"share_rig", share(rig_m_per_N)}};
}

ComplianceBudget ComplianceBudget::from_json(const nlohmann::json& j) {
  ComplianceBudget b;
  b.model = j.at("model").get<std::string>();
  b.bending_m_per_N = 1e-3 * j.at("bending_mm_per_N").get<double>();
  b.shear_m_per_N = 1e-3 * j.at("shear_mm_per_N").get<double>();
  b.discreteness_m_per_N = 1e-3 * j.at("discreteness_mm_per_N").get<double>();
  b.unexplained_m_per_N = 1e-3 * j.at("unexplained_mm_per_N").get<double>();
  b.local_m_per_N = 1e-3 * j.at("local_contact_mm_per_N").get<double>();
  b.rig_m_per_N = 1e-3 * j.at("rig_mm_per_N").get<double>();
  return b;
}

}  // namespace straw::comparison
