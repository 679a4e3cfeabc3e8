// The real brace-root recordings (Instron Bluehill, kept in cases/recordings/brace_root_1267/data)
// run end to end (about a minute: 17 recordings, 40 000 samples, labelled slow).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "cases/src/case_file.h"
#include "compare/diagnosis/diagnose.h"

using namespace straw::diagnosis;
namespace fs = std::filesystem;

TEST(Diagnose, RealBraceRootsEndToEnd) {
  const fs::path series = fs::path(STRAW_SOURCE_DIR) / "cases/recordings/brace_root_1267";
  const Series s = read_series(series.string());
  EXPECT_EQ(s.tests.size(), 17u);
  EXPECT_EQ(s.skipped_rows(), 0u);
  const Diagnosis d = diagnose(s);
  EXPECT_TRUE(std::isfinite(d.after.rmse));
  EXPECT_LE(d.after.rmse, d.before.rmse);
  // Monotone loading on one span: shear and load-train compliance cannot be identified.
  for (const auto& c : d.candidates)
    if (c.id == "shear_deformation" || c.id == "load_train_compliance" || c.id == "support_friction")
      EXPECT_FALSE(c.testable) << c.id;
  EXPECT_FALSE(d.missing_physics.empty()) << "yielding roots are not Euler-Bernoulli beams";
  // Issue 13: one speed, monotone loading: viscoelasticity and damage cannot be shown; the
  // softening is damage or left unexplained, and the report says which experiment would tell.
  for (const auto& c : d.candidates)
    if (c.id == "viscoelasticity" || c.id == "damage" || c.id == "local_indentation")
      EXPECT_FALSE(c.testable) << c.id;
  for (const auto& m : d.missing_physics)
    EXPECT_TRUE(m == "damage" || m == "unexplained" || m == "large_deflection" || m == "seating_toe") << m;
  bool told = false;
  for (const auto& [id, st] : d.identifiability)
    if (id == "damage") told = st.find("unload-reload cycle") != std::string::npos;
  EXPECT_TRUE(told);
  // Every named mechanism: parameters inside their physical range (off the bounds by more than
  // one sd) and determined (sd below half the value).
  const auto j = diagnosis_json(s, d);
  for (const auto& [mech, pm] : j["parameters"]["mechanisms"].items())
    for (const auto& [name, p] : pm["parameters"].items()) {
      const double v = p["value"], sd = p["sd"];
      EXPECT_LT(sd, 0.5 * std::abs(v)) << mech << " " << name;
      if (p.contains("physical_range")) {
        EXPECT_GT(v - p["physical_range"][0].get<double>(), sd) << mech << " " << name;
        EXPECT_GT(p["physical_range"][1].get<double>() - v, sd) << mech << " " << name;
      }
    }
  std::cout << "brace roots: missing_physics =";
  for (const auto& m : d.missing_physics) std::cout << " " << m;
  std::cout << "; rmse " << d.before.rmse << " -> " << d.after.rmse << " N\n";
}
