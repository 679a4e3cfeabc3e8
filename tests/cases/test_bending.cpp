// Eq. 6-7, the line fits and the shared section readers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cases/src/bending.h"
#include "fem_reference/beam/beam_theory.h"

using namespace straw;

TEST(Eq7, AnnulusSecondMomentOfThePaperStraw) {
  // D = 4.34 mm, t = 0.42 mm -> d = 3.50 mm; I = pi/64 (4.34^4 - 3.5^4) = 10.0490 mm^4.
  const double I = annulus_second_moment(4.34e-3, 0.42e-3);
  EXPECT_NEAR(I * 1e12, std::numbers::pi / 64 * (std::pow(4.34, 4) - std::pow(3.5, 4)), 1e-9);
  EXPECT_NEAR(I * 1e12, 10.0490, 1e-4);
  // Solid rod limit.
  EXPECT_NEAR(annulus_second_moment(2.0, 1.0), std::numbers::pi / 4.0, 1e-12);
}

TEST(Eq6, ModulusAndSlopeAreInverse) {
  const double I = annulus_second_moment(4.34e-3, 0.42e-3);
  const double E = 1.9363e9, L = 71e-3;
  const double k = slope_eq6(E, L, I);
  EXPECT_NEAR(modulus_eq6(k, L, I), E, 1e-3);
  // F L^3 / (48 S I) with F = 1 N at S = 1/k.
  EXPECT_NEAR(modulus_eq6(k, L, I), 1.0 * L * L * L / (48.0 * (1.0 / k) * I), 1e-3);
}

TEST(Eq6, AgreesWithEulerBernoulliCompliance) {
  beam::TubeSection s{4.34e-3, 0.42e-3};
  const auto m = beam::BeamMaterial::isotropic(2e9, 0.3);
  const double c = beam::euler_bernoulli_compliance(0.071, s, m);
  EXPECT_NEAR(modulus_eq6(1.0 / c, 0.071, annulus_second_moment(4.34e-3, 0.42e-3)), 2e9, 1e-2);
}

TEST(Beam, CowperThinTubeLimitAndSolidRod) {
  // Thin-walled limit 2(1+nu)/(4+3nu); solid circle 6(1+nu)/(7+6nu).
  beam::TubeSection thin{1.0, 1e-6};
  EXPECT_NEAR(beam::cowper_shear_coefficient(thin, 0.3), 2 * 1.3 / (4 + 0.9), 1e-5);
  beam::TubeSection solid{1.0, 0.5};
  EXPECT_NEAR(beam::cowper_shear_coefficient(solid, 0.3), 6 * 1.3 / (7 + 1.8), 1e-12);
}

TEST(Beam, TimoshenkoAddsShearCompliance) {
  beam::TubeSection s{4.34e-3, 0.42e-3};
  auto m = beam::BeamMaterial::isotropic(2e9, 0.4);
  const double L = 0.071;
  const double extra = beam::timoshenko_compliance(L, s, m) - beam::euler_bernoulli_compliance(L, s, m);
  EXPECT_NEAR(extra, L / (4 * beam::cowper_shear_coefficient(s, 0.4) * m.shear_modulus_Pa * s.area()),
              1e-15);
  EXPECT_GT(extra, 0);
}

TEST(LineFit, RecoversAnExactLineAndRejectsDegenerateData) {
  std::vector<double> x{0, 1, 2, 3}, y{1, 3, 5, 7};
  auto f = fit_line(x, y);
  EXPECT_NEAR(f.slope, 2.0, 1e-12);
  EXPECT_NEAR(f.intercept, 1.0, 1e-12);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  EXPECT_THROW(fit_line({1, 1}, {2, 3}), std::invalid_argument);
  auto g = fit_line_through_origin({1, 2}, {2, 4});
  EXPECT_NEAR(g.slope, 2.0, 1e-12);
}

TEST(Readers, RigRejectsSpanLongerThanSpecimen) {
  auto f = CaseFile::parse(
      "[specimen]\nouter_diameter_mm = 4.34\nwall_thickness_mm = 0.42\nlength_mm = 81\n"
      "mass_per_length_kg_per_m = 1.67e-3\n"
      "[rig]\nspan_mm = 90\nsupport_contact_length_mm = 5\nindenter_diameter_mm = 8\n"
      "speed_mm_per_min = 10\n",
      "c.toml");
  auto root = f->root();
  const Specimen s = read_specimen(root);
  EXPECT_NEAR(s.outer_diameter_m, 4.34e-3, 1e-15);
  try {
    read_rig(root, s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.field(), "[rig] span_mm");
  }
}

TEST(Readers, WallThickerThanRadius) {
  auto f = CaseFile::parse(
      "[specimen]\nouter_diameter_mm = 4\nwall_thickness_mm = 2.5\nlength_mm = 81\n"
      "mass_per_length_kg_per_m = 1e-3\n",
      "c.toml");
  EXPECT_THROW(read_specimen(f->root()), InputError);
}

#include "cases/src/plot.h"
TEST(Plot, GnuplotRendersAnSvgWithTheSeriesLabel) {
  Plot p;
  p.title = "force-deflection";
  p.x_label = "deflection (mm)";
  p.y_label = "force (N)";
  p.series.push_back({"dem_curve", {0, 0.1, 0.2}, {0, 0.3, 0.6}});
  const std::string svg = render_svg(p);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("dem_curve"), std::string::npos);
  p.series[0].x.pop_back();
  EXPECT_THROW(render_svg(p), std::invalid_argument);
}

#include <cstdio>
#include <fstream>
#include "cases/src/results.h"
TEST(Results, CsvRoundTripAndErrorsNameLineAndColumn) {
  const std::string path = ::testing::TempDir() + "/t.csv";
  CsvTable t{{"deflection_mm", "force_N"}, {{0, 0}, {0.1, 0.25}}};
  write_csv(path, t);
  const CsvTable back = read_csv(path);
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_DOUBLE_EQ(back.rows[1][1], 0.25);
  EXPECT_EQ(column_index(back, "force_N", path), 1u);
  EXPECT_THROW(column_index(back, "load_N", path), InputError);
  {
    std::ofstream o(path);
    o << "a_mm,b_N\n1,2\n3,x4\n";
  }
  try {
    read_csv(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "b_N");
  }
  std::remove(path.c_str());
}

// parse_csv reads a text as read_csv reads the file holding it: the numbers as written (to_string's ten
// significant digits, not the table's own), and errors naming the given path and the line.
TEST(Results, ParseCsvReadsTheTextAsTheFileHoldsIt) {
  const std::string path = ::testing::TempDir() + "/p.csv";
  const CsvTable t{{"x_mm", "E_GPa"}, {{1.0 / 3.0, 2.0}, {0.5, 1.23456789012345}}};
  write_csv(path, t);
  const CsvTable from_text = parse_csv(t.to_string(), path), from_file = read_csv(path);
  EXPECT_EQ(from_text.columns, from_file.columns);
  EXPECT_EQ(from_text.rows, from_file.rows);
  EXPECT_EQ(from_text.rows[0][0], 0.3333333333);  // as written, not 1/3
  EXPECT_NE(from_text.rows[0][0], t.rows[0][0]);
  try {
    parse_csv("a_mm,b_N\n1,2\n3\n", "table.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "table.csv");
    EXPECT_EQ(e.line(), 3);
  }
  std::remove(path.c_str());
}
