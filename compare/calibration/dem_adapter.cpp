// The one file where the calibration layer meets the DEM engine, through the public contract of
// dem/dem_bending_test.h only: load the case once, set the bond parameters of each run, run the
// bending test, report E_eq6_Pa and the engine's summary.
#include <cmath>
#include <memory>
#include <stdexcept>

#include "model.h"

#include "dem/dem_bending_test.h"

namespace straw::calibration {

RunModel make_dem_model(const std::string& case_path) {
  auto base = std::make_shared<const dem::DemBendingCase>(dem::load_dem_bending_case(case_path));
  return [base](const nlohmann::json& p) {
    dem::DemBendingCase c = *base;  // the engine-defined parts are shared read-only
    if (p.contains("disk_radius_m")) c.bond.disk_radius_m = p["disk_radius_m"].get<double>();
    if (p.contains("normal_stiffness_per_area_N_per_m3"))
      c.bond.normal_stiffness_per_area_N_per_m3 = p["normal_stiffness_per_area_N_per_m3"].get<double>();
    if (p.contains("shear_stiffness_per_area_N_per_m3"))
      c.bond.shear_stiffness_per_area_N_per_m3 = p["shear_stiffness_per_area_N_per_m3"].get<double>();
    const dem::DemBendingResult r = dem::run_dem_bending_test(c, dem::RunOptions{});
    if (!std::isfinite(r.E_eq6_Pa) || r.E_eq6_Pa <= 0)
      throw std::runtime_error("the DEM run gave a non-physical modulus E_eq6 = " + std::to_string(r.E_eq6_Pa) + " Pa");
    nlohmann::json summary = r.to_json();
    // Timing is not a result: keep the stored results identical whatever the machine load.
    for (const char* k : {"wall_s", "wall_time_s"}) summary.erase(k);
    return nlohmann::json{{"E_GPa", r.E_eq6_Pa * 1e-9}, {"model", "dem"}, {"dem", summary}};
  };
}

}  // namespace straw::calibration
