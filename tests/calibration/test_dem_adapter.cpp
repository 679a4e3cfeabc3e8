// The DEM adapter: a sweep's parameters reach the engine's BondParameters, and E_GPa is the
// engine's Eq. 6 modulus (one fast run of the axis-bonded straw, twice).
#include <gtest/gtest.h>

#include "compare/calibration/model.h"
#include "dem/dem_bending_test.h"

using namespace straw::calibration;

TEST(DemAdapter, PassesBondParametersAndReturnsTheEngineModulus) {
  const std::string path = STRAW_SOURCE_DIR "/compare/calibration/cases/axis_chain.toml";
  const RunModel model = make_dem_model(path);
  const nlohmann::json p = {{"disk_radius_m", 2.5e-3},
                            {"normal_stiffness_per_area_N_per_m3", 1e8},
                            {"shear_stiffness_per_area_N_per_m3", 1e8}};
  const nlohmann::json r = model(p);

  auto c = straw::dem::load_dem_bending_case(path);
  c.bond.disk_radius_m = 2.5e-3;
  c.bond.normal_stiffness_per_area_N_per_m3 = 1e8;
  c.bond.shear_stiffness_per_area_N_per_m3 = 1e8;
  const auto direct = straw::dem::run_dem_bending_test(c);
  EXPECT_EQ(r["E_GPa"].get<double>(), direct.E_eq6_Pa * 1e-9) << "the DEM is deterministic and the adapter adds nothing";
  EXPECT_FALSE(r["dem"].contains("wall_s")) << "timing is not stored as a result";
  EXPECT_GT(r["E_GPa"].get<double>(), 0);
}
