// The case-file reader: every bad input is an error naming file, line and field.
#include <gtest/gtest.h>

#include "case_file.h"

using straw::CaseFile;
using straw::InputError;

namespace {
// Run `f` on the root table of `text`; return the InputError it throws.
template <class F>
InputError error_of(const std::string& text, F f) {
  try {
    auto file = CaseFile::parse(text, "case.toml");
    f(file->root());
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown for:\n" << text;
  return InputError("", 0, "", "");
}
}  // namespace

TEST(CaseFile, ReadsNumbersAndIntegersAsNumbers) {
  auto f = CaseFile::parse("[a]\nx = 4\ny = 2.5\n", "c.toml");
  auto a = f->root().table("a");
  EXPECT_DOUBLE_EQ(a.number("x"), 4.0);
  EXPECT_DOUBLE_EQ(a.number("y"), 2.5);
  EXPECT_NO_THROW(a.finish());
}

TEST(CaseFile, UnknownKeyNamesFileLineAndKey) {
  auto e = error_of("[rig]\nspan_mm = 71\nspam_mm = 3\n", [](const straw::Table& r) {
    auto t = r.table("rig");
    t.number("span_mm");
    t.finish();
  });
  EXPECT_EQ(e.file(), "case.toml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.field(), "[rig] spam_mm");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
}

TEST(CaseFile, WrongTypeIsAnError) {
  auto e = error_of("[rig]\n\nspan_mm = \"seventy\"\n",
                    [](const straw::Table& r) { r.table("rig").number("span_mm"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("expected a number, got a string"), std::string::npos);
}

TEST(CaseFile, MissingValuePointsAtTheTable) {
  auto e = error_of("x = 1\n[rig]\nother = 2\n",
                    [](const straw::Table& r) { r.table("rig").number("span_mm"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.field(), "[rig] span_mm");
  EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos);
}

TEST(CaseFile, NonPhysicalValuesAreRejected) {
  auto neg = error_of("[b]\nradius_mm = -1\n",
                      [](const straw::Table& r) { r.table("b").number("radius_mm", straw::positive); });
  EXPECT_NE(std::string(neg.what()).find("must be > 0"), std::string::npos);
  auto nu = error_of("[m]\npoisson = 0.5\n", [](const straw::Table& r) {
    r.table("m").number("poisson", straw::poisson_ratio);
  });
  EXPECT_NE(std::string(nu.what()).find("(-1, 0.5)"), std::string::npos);
  auto e0 = error_of("[m]\nrestitution = 0\n", [](const straw::Table& r) {
    r.table("m").number("restitution", straw::unit_interval_open_closed);
  });
  EXPECT_EQ(e0.line(), 2);
  auto nan = error_of("[m]\nx = nan\n", [](const straw::Table& r) { r.table("m").number("x"); });
  EXPECT_NE(std::string(nan.what()).find("finite"), std::string::npos);
}

TEST(CaseFile, ChoiceListsTheAlternatives) {
  auto e = error_of("[bond]\ntopology = \"ring\"\n", [](const straw::Table& r) {
    r.table("bond").choice("topology", {"axis", "contact"});
  });
  EXPECT_NE(std::string(e.what()).find("'axis', 'contact'"), std::string::npos);
}

TEST(CaseFile, SyntaxErrorHasTheParserLine) {
  try {
    CaseFile::parse("[a]\nx = 1\ny = = 2\n", "bad.toml");
    FAIL() << "parse accepted bad TOML";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.toml");
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(CaseFile, UnknownTopLevelSection) {
  auto f = CaseFile::parse("[specimen]\n[dme]\n", "c.toml");
  try {
    f->check_top_level(straw::known_case_sections());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "dme");
  }
}

TEST(CaseFile, MissingFileIsAnError) {
  EXPECT_THROW(CaseFile::load("/nonexistent/case.toml"), InputError);
}
