// Singular FE systems are errors that say why, not NaN or garbage results: a tube whose support
// patch covers no quadrature point of the mesh (a patch narrower than the quadrature spacing) has
// no support.  With the traction load the support traction would be 0/0; with the contact load
// the vertical rigid translation is left free, which the check of the rigid-body modes before
// solving reports.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "fem_reference/tube_bending.h"

using namespace straw::fem;

namespace {

TubeCase base_case() {
  return load_tube_case(std::string(STRAW_SOURCE_DIR) + "/cases/verification/fe_timoshenko.toml");
}

std::string error_of(const TubeCase& c) {
  try {
    const TubeResult r = run_tube_bending(c);
    return "no error: slope_beam " + std::to_string(r.slope_beam_N_per_m) + " N/m, E_eq6 " +
           std::to_string(r.E_eq6_load_Pa) + " Pa";
  } catch (const std::exception& e) {
    return e.what();
  }
}

constexpr double pi = 3.14159265358979323846;

}  // namespace

TEST(TubeSingular, ControlTheBaseCaseSolves) {
  const TubeResult r = run_tube_bending(base_case());
  EXPECT_TRUE(std::isfinite(r.slope_beam_N_per_m));
  EXPECT_GT(r.slope_beam_N_per_m, 0);
}

TEST(TubeSingular, TractionWithoutSupportIsAnErrorNamingThePatch) {
  TubeCase c = base_case();
  c.fem.support_patch_angle_rad = 0.01 * pi / 180.0;  // 0.01 degrees: between quadrature points
  const std::string e = error_of(c);
  EXPECT_NE(e.find("the support patch covers no quadrature point"), std::string::npos) << e;
  EXPECT_NE(e.find("support_patch_angle_deg"), std::string::npos) << e;
}

TEST(TubeSingular, TractionWithoutLoadIsAnErrorNamingThePatch) {
  TubeCase c = base_case();
  c.fem.load_patch_angle_rad = 0.01 * pi / 180.0;
  const std::string e = error_of(c);
  EXPECT_NE(e.find("the load patch covers no quadrature point"), std::string::npos) << e;
}

TEST(TubeSingular, ContactWithoutSupportLeavesTheVerticalTranslationFree) {
  TubeCase c = base_case();
  c.fem.load = LoadModel::contact;
  c.fem.support_patch_angle_rad = 0.01 * pi / 180.0;
  const std::string e = error_of(c);
  EXPECT_NE(e.find("FE system singular: the constraints leave the vertical translation (along y) "
                   "of the tube free"), std::string::npos) << e;
  EXPECT_NE(e.find("support patch covers no quadrature point"), std::string::npos) << e;
}
