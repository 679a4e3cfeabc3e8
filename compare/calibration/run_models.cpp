#include "compare/calibration/run_models.h"

#include <stdexcept>

namespace straw::calibration {

double synthetic_modulus_GPa(double disk_radius_m, double k_nb, double k_tb) {
  const double r_mm = disk_radius_m * 1e3;
  return 0.043e-9 * r_mm * r_mm / (1.0 / k_nb + 0.5 / k_tb);
}

namespace {
double get(const nlohmann::json& p, const char* key) {
  if (!p.contains(key) || !p[key].is_number())
    throw std::invalid_argument(std::string("model parameters: '") + key + "' is missing");
  return p[key].get<double>();
}
}  // namespace

RunModel make_model(const std::string& name, const std::string& case_path) {
  if (name == "dem") return make_dem_model(case_path);
  if (name == "synthetic") {
    return [](const nlohmann::json& p) {
      const double E = synthetic_modulus_GPa(get(p, "disk_radius_m"), get(p, "normal_stiffness_per_area_N_per_m3"),
                                             get(p, "shear_stiffness_per_area_N_per_m3"));
      return nlohmann::json{{"E_GPa", E}, {"model", "synthetic"}};
    };
  }
  throw std::invalid_argument("unknown model '" + name + "' (choose dem or synthetic)");
}

std::optional<ClosedFormRoute> closed_form_route(const std::string& model, const std::string& case_path) {
  if (model == "dem") return dem_closed_form_route(case_path);
  return std::nullopt;
}

}  // namespace straw::calibration
