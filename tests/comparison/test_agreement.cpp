#include <gtest/gtest.h>

#include "compare/comparison/agreement.h"

using namespace straw::comparison;

TEST(Agreement, GateFailsOutsideToleranceAndOnMissingValues) {
  Quantity q{"E_eq6_centreline_GPa", 1.95, 1.9363, 1.93, "fem", 0.02, ""};
  EXPECT_NEAR(q.rel_diff(), (1.95 - 1.9363) / 1.9363, 1e-15);
  EXPECT_TRUE(q.pass());
  q.dem = 2.1;
  EXPECT_FALSE(q.pass());
  q.dem = not_available;
  EXPECT_FALSE(q.pass());  // a missing value never passes a gate
  q.tolerance = not_available;
  EXPECT_TRUE(q.pass());   // ungated: reported only
  ComparisonOutcome o{{q, Quantity{"slope_N_per_mm", 2.0, 1.0, 1.0, "beam", 0.1, "contact"}}};
  EXPECT_FALSE(o.pass());
  ASSERT_EQ(o.failures().size(), 1u);
  EXPECT_NE(o.failures()[0].find("slope_N_per_mm"), std::string::npos);
  EXPECT_NE(o.failures()[0].find("100 %"), std::string::npos);
  EXPECT_EQ(o.to_json()["pass"], false);
}

TEST(Agreement, GatesComeFromTheCaseFileAndMisspeltNamesAreErrors) {
  auto f = straw::CaseFile::parse("[compare]\nreference = \"beam\"\n[compare.tolerance]\nE_eq6_GPa = 0.02\n", "c.toml");
  auto g = read_gates(f->root().table("compare"), {"E_eq6_GPa", "slope_N_per_mm"});
  EXPECT_EQ(g.reference, "beam");
  EXPECT_DOUBLE_EQ(g.tolerance_for("E_eq6_GPa"), 0.02);
  EXPECT_TRUE(std::isnan(g.tolerance_for("slope_N_per_mm")));
  auto bad = straw::CaseFile::parse("[compare]\n[compare.tolerance]\nE_eq7_GPa = 0.02\n", "c.toml");
  try {
    read_gates(bad->root().table("compare"), {"E_eq6_GPa"});
    FAIL();
  } catch (const straw::InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "[compare.tolerance] E_eq7_GPa");
  }
}
