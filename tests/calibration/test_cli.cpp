// The `straw anova` command end to end: output, --json, and the exit code of bad input.
#include <gtest/gtest.h>

#include "tests/common/run_command.h"
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {
using Output = test_support::CommandOutput;
Output run(const std::string& args) { return test_support::run_command(std::string(STRAW_BINARY) + " " + args); }
const std::string table4 = STRAW_SOURCE_DIR "/cases/paper/table4.csv";
}  // namespace

TEST(AnovaCommand, PrintsTable5) {
  const auto o = run("anova " + table4 + " --transform sqrt --shift 1");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("R^2 0.9561"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("Adeq Precision 11.17"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("6.6354"), std::string::npos) << o.text;
}

TEST(AnovaCommand, JsonHasNoNaN) {
  const auto o = run("anova " + table4 + " --transform sqrt --shift 1 --json");
  ASSERT_EQ(o.status, 0) << o.text;
  const auto j = nlohmann::json::parse(o.text);
  EXPECT_NEAR(j["r_squared"].get<double>(), 0.9561, 0.5e-4);
  EXPECT_TRUE(j["anova_partial"][11]["p"]["value"].is_null());
  EXPECT_FALSE(j["anova_partial"][11]["p"]["why_not"].get<std::string>().empty());
}

TEST(AnovaCommand, BadInputExitsWithTheFileLineAndColumn) {
  const auto path = (std::filesystem::temp_directory_path() / "straw-test-bad-table.csv").string();
  std::ofstream(path) << "run,a,b,c,E_GPa\n1,1,1,1,1\n2,1,1,oops,2\n";
  const auto o = run("anova " + path);
  EXPECT_EQ(o.status, 2) << o.text;
  EXPECT_NE(o.text.find(path + ":3: c (column 4): 'oops' is not a number"), std::string::npos) << o.text;
  const auto t = run("anova " + table4 + " --transform cube");
  EXPECT_EQ(t.status, 2) << t.text;
  EXPECT_NE(t.text.find("--transform"), std::string::npos) << t.text;
  std::filesystem::remove(path);
}
