// The report is rebuilt from result files alone.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cases/src/case_file.h"
#include "compare/comparison/agreement.h"
#include "compare/comparison/compliance_budget.h"
#include "compare/comparison/report.h"
#include "cases/src/results.h"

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

// Issue 14.6: the verdict lists what is gated and what is only reported; figures to 4 significant
// digits; the evaluation point and fit window on the force-deflection plot; summaries as tables;
// provenance.
TEST(Report, VerdictDigitsMarkersTablesProvenance) {
  const std::string dir = ::testing::TempDir() + "/straw_report_test_14_6";
  std::filesystem::remove_all(dir);
  straw::make_directories(dir + "/dem");
  straw::write_csv(dir + "/dem/force_displacement.csv",
                   {{"time_s", "indenter_displacement_mm", "centreline_deflection_mm", "force_N"},
                    {{0, 0, 0, 0}, {1, 0.2, 0.1, 0.25}, {2, 0.4, 0.2, 0.5}}});
  ComparisonOutcome o{{Quantity{"E_eq6_centreline_GPa", 1.8841253468, 1.8983, 1.8916, "fem", 0.02, "mapped"},
                       Quantity{"E_eq6_indenter_GPa", 1.8279, 1.8744, 1.8916, "fem", NAN, "reported"}}};
  nlohmann::json j = o.to_json();
  j["case"] = "unit-test";
  j["fem_slope_beam_N_per_mm"] = 2.558279402214905;
  j["evaluation_deflection_mm"] = 0.3;
  j["provenance"] = {{"command", "straw compare x.toml --out d"}, {"commit", "abc123"},
                     {"date_utc", "2026-12-16T00:00:00Z"}, {"wall_s", 6.634}};
  straw::write_json(dir + "/comparison.json", j);
  Study s{"p",   "FE degree p", "p-study", {"p", "E_GPa"}, {{2, 1.89831234}, {3, 1.89832345}}, 0, {1},
          false, false,         "p",       "E (GPa)"};
  s.summary = {{"section", {{"observed_order", 1.9234567}, {"extrapolated_GPa", 1.898312345}}}};
  write_study(dir, s);
  write_comparison_report(dir);
  std::ifstream in(dir + "/report.html");
  std::stringstream html;
  html << in.rdbuf();
  const std::string r = html.str();
  EXPECT_NE(r.find("All 1 gates pass"), std::string::npos) << r;
  EXPECT_NE(r.find("Gated: <code>E_eq6_centreline_GPa</code>"), std::string::npos);
  EXPECT_NE(r.find("Reported, not gated: <code>E_eq6_indenter_GPa</code>"), std::string::npos);
  EXPECT_NE(r.find(">1.884<"), std::string::npos);      // 4 significant digits
  EXPECT_EQ(r.find("1.88413"), std::string::npos);
  EXPECT_NE(r.find("evaluation 0.3 mm"), std::string::npos);  // marker label in the SVG
  EXPECT_NE(r.find("fit window"), std::string::npos);
  EXPECT_NE(r.find("<th>observed_order</th>"), std::string::npos);  // the summary as a table
  EXPECT_EQ(r.find("observed_order = "), std::string::npos);
  EXPECT_NE(r.find("commit <code>abc123</code>"), std::string::npos);
  EXPECT_NE(r.find("wall time 6.634 s"), std::string::npos);
  std::filesystem::remove_all(dir);
}
