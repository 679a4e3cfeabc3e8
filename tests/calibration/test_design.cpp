// The designs of Table 2 and Table 3, generated from the paper's case file.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "compare/calibration/design.h"

using namespace straw::calibration;

namespace {
CalibrationSettings paper_settings() {
  auto file = straw::CaseFile::load(STRAW_SOURCE_DIR "/cases/paper/calibration.toml");
  return read_calibration(file->root());
}
// Table 3's printed level, compared at the precision it is printed with (one or two significant digits).
bool printed_equal(double actual, double printed) { return std::fabs(actual - printed) <= 1e-3 * std::fabs(printed); }
}  // namespace

TEST(BoxBehnken, RunsAreTable3EdgeMidpointsAndCentre) {
  const auto s = paper_settings();
  ASSERT_EQ(s.factors.size(), 3u);
  const auto runs = box_behnken(s.factors, s.centre_points);
  ASSERT_EQ(runs.size(), 15u);
  // Table 3 levels (low, middle, high) per factor.
  const double levels[3][3] = {{1, 5.5, 10}, {1e6, 5e9, 1e10}, {1e6, 5e9, 1e10}};
  // Table 4's coded design matrix, in its order.
  const int table4[15][3] = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}, {1, 1, 0}, {-1, 0, -1}, {1, 0, -1},
                             {-1, 0, 1},  {1, 0, 1},  {0, -1, -1}, {0, 1, -1}, {0, -1, 1}, {0, 1, 1},
                             {0, 0, 0},   {0, 0, 0},  {0, 0, 0}};
  std::set<std::vector<double>> edges;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    int zeros = 0;
    for (int f = 0; f < 3; ++f) {
      EXPECT_EQ(runs[r].coded[f], table4[r][f]) << "run " << r + 1 << " factor " << f;
      EXPECT_TRUE(printed_equal(runs[r].actual[f], levels[f][table4[r][f] + 1]))
          << "run " << r + 1 << " factor " << f << ": " << runs[r].actual[f];
      zeros += runs[r].coded[f] == 0;
    }
    if (r < 12) {
      EXPECT_EQ(zeros, 1) << "an edge midpoint of the cube has exactly one factor at its middle level";
      edges.insert(runs[r].coded);
    } else {
      EXPECT_EQ(zeros, 3) << "centre point";
    }
  }
  EXPECT_EQ(edges.size(), 12u) << "the 12 edge midpoints are all different (a cube has 12 edges)";
  // The middle level is the midpoint of low and high (coded 0), which Table 3 prints as 5x10^9.
  EXPECT_DOUBLE_EQ(runs[12].actual[1], 0.5 * (1e6 + 1e10));
}

TEST(BoxBehnken, GeneralFactorCount) {
  EXPECT_EQ(box_behnken_coded(4, 3).size(), 6u * 4 + 3);
  EXPECT_THROW(box_behnken_coded(1, 3), std::invalid_argument);
}

TEST(SingleFactorDesign, IsTable2) {
  const auto s = paper_settings();
  const auto runs = single_factor_design(s.factors);
  ASSERT_EQ(runs.size(), 15u);
  const double Rb[5] = {1, 2.5, 5, 7.5, 10}, k[5] = {1e6, 1e7, 1e8, 1e9, 1e10};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(runs[i].actual, (std::vector<double>{Rb[i], 1e8, 1e8})) << "run " << i + 1;
    EXPECT_EQ(runs[5 + i].actual, (std::vector<double>{5, k[i], 1e8})) << "run " << i + 6;
    EXPECT_EQ(runs[10 + i].actual, (std::vector<double>{5, 1e8, k[i]})) << "run " << i + 11;
  }
  EXPECT_EQ(runs[0].group, "R_b");
  EXPECT_EQ(runs[7].group, "k_nb");
  EXPECT_EQ(runs[14].group, "k_tb");
}

TEST(CalibrationSection, BadInputNamesFileLineAndKey) {
  const std::string text =
      "[calibration]\n"
      "[[calibration.factor]]\n"
      "parameter = \"disk_radius_mm\"\n"
      "low = 10.0\n"
      "high = 1.0\n"
      "sensitivity_levels = [1.0]\n"
      "sensitivity_base = 5.0\n";
  try {
    read_calibration(straw::CaseFile::parse(text, "c.toml")->root());
    FAIL() << "no error for high < low";
  } catch (const straw::InputError& e) {
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(std::string(e.what()).find("c.toml:5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("high"), std::string::npos) << e.what();
  }
  const std::string unknown =
      "[calibration]\n[[calibration.factor]]\nparameter = \"radius\"\nlow = 1.0\nhigh = 2.0\n"
      "sensitivity_levels = [1.0]\nsensitivity_base = 1.0\n";
  EXPECT_THROW(read_calibration(straw::CaseFile::parse(unknown, "c.toml")->root()), straw::InputError);
  const std::string extra = "[calibration]\ncentre_pionts = 3\n[[calibration.factor]]\nparameter = \"disk_radius_mm\"\n"
                            "low = 1.0\nhigh = 2.0\nsensitivity_levels = [1.0]\nsensitivity_base = 1.0\n";
  EXPECT_THROW(read_calibration(straw::CaseFile::parse(extra, "c.toml")->root()), straw::InputError);
}

TEST(CalibrationSection, PaperValuesComeFromTheCaseFile) {
  const std::string factor =
      "[[calibration.factor]]\nparameter = \"disk_radius_mm\"\nlow = 1.0\nhigh = 10.0\n"
      "sensitivity_levels = [1.0, 10.0]\nsensitivity_base = 5.0\n";
  const std::string paper = "[calibration.paper]\ndisk_radius_mm = 2.11\nsimulated_E_GPa = 1.8548\n";
  const auto s = read_calibration(straw::CaseFile::parse("[calibration]\n" + paper + factor, "c.toml")->root());
  ASSERT_TRUE(s.paper.has_value());
  EXPECT_EQ(s.paper->actual, (std::vector<double>{2.11}));
  EXPECT_EQ(s.paper->simulated_E_GPa, 1.8548);
  EXPECT_TRUE(s.factors[0].paper_end_E_GPa.empty());
  const auto none = read_calibration(straw::CaseFile::parse("[calibration]\n" + factor, "c.toml")->root());
  EXPECT_FALSE(none.paper.has_value()) << "no paper point is made up";
  // The paper's point needs every factor's value; nearest-paper needs the point; end values come in pairs.
  EXPECT_THROW(read_calibration(straw::CaseFile::parse(
                   "[calibration]\n[calibration.paper]\nsimulated_E_GPa = 1.8548\n" + factor, "c.toml")->root()),
               straw::InputError);
  EXPECT_THROW(read_calibration(
                   straw::CaseFile::parse("[calibration]\npick_rule = \"nearest-paper\"\n" + factor, "c.toml")->root()),
               straw::InputError);
  EXPECT_THROW(read_calibration(straw::CaseFile::parse(
                   "[calibration]\n" + factor + "paper_end_E_GPa = [0.0107, 0.6912, 1.0]\n", "c.toml")->root()),
               straw::InputError);
  const auto ends = read_calibration(
      straw::CaseFile::parse("[calibration]\n" + factor + "paper_end_E_GPa = [0.0107, 0.6912]\n", "c.toml")->root());
  EXPECT_EQ(ends.factors[0].paper_end_E_GPa, (std::vector<double>{0.0107, 0.6912}));
}
