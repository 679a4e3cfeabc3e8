// The models a calibration sweep can drive, chosen by name:
//   dem        the DEM three-point bending test (dem/dem_bending_test.h), through dem_adapter.cpp
//   synthetic  a closed-form stand-in with the qualitative trends of Fig. 5, for testing sweeps,
//              fits and solving without the DEM.  It is NOT a model of the straw.
// Parameters (SI): disk_radius_m, normal_stiffness_per_area_N_per_m3, shear_stiffness_per_area_N_per_m3.
// Result: at least E_GPa (the Eq. 6 modulus); the DEM adds its summary under "dem".
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "modulus_reading.h"
#include "sweep.h"

namespace straw::calibration {

/// A model for the case file `case_path`; throws InputError for a bad case file, and
/// std::runtime_error when the model is not available in this build.
RunModel make_model(const std::string& name, const std::string& case_path);

/// The synthetic model: E = c R_b^2 / (1/k_nb + 0.5/k_tb) (GPa with R_b in mm), c = 0.043 GPa m^3/(N mm^2).
double synthetic_modulus_GPa(double disk_radius_m, double k_nb, double k_tb);

/// The DEM adapter (dem_adapter.cpp): the only place that calls the DEM engine.  E_GPa is read
/// by the case's [calibration] modulus_reading (centreline_fit without [calibration]), or by `reading`;
/// the result also carries every reading under E_by_reading.
RunModel make_dem_model(const std::string& case_path);
RunModel make_dem_model(const std::string& case_path, ModulusReading reading);
/// The cost of a DEM run with these bond parameters (dem/run_estimate.h; the guard rails).
std::function<RunEstimate(const nlohmann::json& parameters)> make_dem_estimator(const std::string& case_path);

/// A model's closed-form calibration route: bond parameters (SI keys as a run's parameters) that
/// should give the Eq. 6 modulus `target_Pa`, with the factors it does not solve for taken from
/// `start` (SI).  calibrate validates them with a model run next to the regression's pick.
struct ClosedFormRoute {
  std::function<nlohmann::json(double target_Pa, const nlohmann::json& start)> solve;
  std::string description;
};
/// The route of a model, if it has one (the DEM: its bond network as a beam); none for synthetic.
std::optional<ClosedFormRoute> closed_form_route(const std::string& model, const std::string& case_path);
ClosedFormRoute dem_closed_form_route(const std::string& case_path);

}  // namespace straw::calibration
