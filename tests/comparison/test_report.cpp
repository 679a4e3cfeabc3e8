// The report is rebuilt from result files alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "case_file.h"
#include "compare/comparison/agreement.h"
#include "compare/comparison/compliance_budget.h"
#include "compare/comparison/report.h"
#include "results.h"

using namespace straw::comparison;

TEST(Report, BuiltFromResultFilesOnly) {
  const std::string dir = ::testing::TempDir() + "/straw_report_test";
  std::filesystem::remove_all(dir);
  straw::make_directories(dir + "/dem");
  straw::write_csv(dir + "/dem/force_displacement.csv",
                   {{"time_s", "indenter_displacement_mm", "centreline_deflection_mm", "force_N"},
                    {{0, 0, 0, 0}, {1, 0.2, 0.1, 0.25}, {2, 0.4, 0.2, 0.5}}});
  ComparisonOutcome o{{Quantity{"E_eq6_centreline_GPa", 1.8, 1.9, 1.91, "fem", 0.02, "shear"}}};
  ComplianceBudget b;
  b.model = "beam";
  b.bending_m_per_N = 3e-4;
  b.shear_m_per_N = 1e-5;
  nlohmann::json j = o.to_json();
  j["case"] = "unit-test";
  j["budgets"] = {b.to_json()};
  j["fem_slope_beam_N_per_mm"] = 2.5;
  j["notes"] = {"the DEM has soft Hertz contacts"};
  straw::write_json(dir + "/comparison.json", j);
  Study s{"span", "agreement over span", "E vs L/D", {"span_to_diameter", "E_dem_GPa", "E_fem_GPa"},
          {{8, 1.8, 1.9}, {16, 1.85, 1.9}}, 0, {1, 2}, false, false, "L/D", "E (GPa)"};
  write_study(dir, s);

  write_comparison_report(dir);
  std::ifstream in(dir + "/report.html");
  std::stringstream html;
  html << in.rdbuf();
  const std::string r = html.str();
  EXPECT_NE(r.find("GATE FAILED"), std::string::npos);  // 1.8 vs 1.9 is a 5.3 % gap > 2 %
  EXPECT_NE(r.find("E_eq6_centreline_GPa"), std::string::npos);
  EXPECT_NE(r.find("agreement over span"), std::string::npos);
  EXPECT_NE(r.find("soft Hertz contacts"), std::string::npos);
  std::size_t svgs = 0;
  for (std::size_t p = r.find("<svg"); p != std::string::npos; p = r.find("<svg", p + 1)) ++svgs;
  EXPECT_EQ(svgs, 2u);  // force-deflection and the study

  // Budget round trip.
  const auto back = ComplianceBudget::from_json(b.to_json());
  EXPECT_NEAR(back.indenter_m_per_N(), b.indenter_m_per_N(), 1e-18);

  std::filesystem::remove(dir + "/comparison.json");
  EXPECT_THROW(write_comparison_report(dir), straw::InputError);
  std::filesystem::remove_all(dir);
}
