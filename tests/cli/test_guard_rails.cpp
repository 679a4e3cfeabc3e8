// Guard rails (issue 14, item 10; cases/src/run_budget.h): a case that would run for more than an
// hour or need more than the machine's memory is refused before it starts, with exit code 5, a
// message naming the file, the estimate, the limit and the key to change; `--force` starts it; and
// the estimate is within a factor of 3 of the CPU time of measured runs (cases the estimate's
// constants were not taken from).
#include <gtest/gtest.h>

#include "tests/common/run_command.h"
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

using Output = test_support::CommandOutput;
using test_support::run_command;

Output run(const std::string& cmd) { return run_command(cmd); }
Output straw(const std::string& args) { return run(std::string(STRAW_BINARY) + " " + args); }
bool has(const Output& o, const std::string& s) { return o.text.find(s) != std::string::npos; }

const std::string source = STRAW_SOURCE_DIR;

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("straw_guard_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  /// A copy of a case file with `sed` expression `edit` applied.
  std::string edited(const std::string& case_file, const std::string& edit, const std::string& name) const {
    const std::string out = (dir / name).string();
    std::system(("sed '" + edit + "' " + source + "/" + case_file + " > " + out).c_str());
    return out;
  }
};

/// CPU time (user + system) of the children waited for so far.
double children_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

}  // namespace

// An explicit run with a 1e-12 s step: ~1e11 steps, days of CPU time.
TEST(GuardRails, ARunBeyondAnHourIsRefusedBeforeItStarts) {
  Scratch s;
  const std::string c =
      s.edited("cases/verification/dem_axis_topology.toml", "s/^dt_safety = 0.5 .*/time_step_s = 1e-12/", "long.toml");
  const Output o = straw("dem " + c + " --method explicit --out " + (s.dir / "out").string());
  EXPECT_EQ(o.status, 5) << o.text;
  EXPECT_TRUE(has(o, "straw: refused: " + c + ": refused before starting: the run is estimated at ")) << o.text;
  EXPECT_TRUE(has(o, "(limit 60 min)")) << o.text;
  EXPECT_TRUE(has(o, "DEM explicit: ")) << o.text;  // how it was estimated
  EXPECT_TRUE(has(o, "Change [dem.solver] method = \"quasi_static\"")) << o.text;
  EXPECT_TRUE(has(o, "time_step_s")) << o.text;
  EXPECT_TRUE(has(o, "--force")) << o.text;
  EXPECT_FALSE(fs::exists(s.dir / "out")) << "a refused run must not start writing";
}

// The same case with --force gets past the guard and starts loading (stopped after a few seconds).
TEST(GuardRails, ForceStartsTheRefusedRun) {
  Scratch s;
  const std::string c =
      s.edited("cases/verification/dem_axis_topology.toml", "s/^dt_safety = 0.5 .*/time_step_s = 1e-12/", "long.toml");
  const Output o = run("timeout 3 " + std::string(STRAW_BINARY) + " dem " + c + " --method explicit --force --out " +
                       (s.dir / "out").string());
  EXPECT_FALSE(has(o, "refused")) << o.text;
  EXPECT_TRUE(has(o, "== DEM loading (explicit)")) << o.text;
  EXPECT_EQ(o.status, 124) << "still running when stopped by timeout: " << o.text;
}

// An FE tube refined 6 times: ~5e8 unknowns, terabytes.
TEST(GuardRails, ARunBeyondTheMachinesMemoryIsRefused) {
  Scratch s;
  const std::string c = s.edited("cases/paper/fe_tube.toml", "s/^refinement = 0/refinement = 6/", "huge.toml");
  const Output o = straw("fem " + c + " --out " + (s.dir / "out").string());
  EXPECT_EQ(o.status, 5) << o.text;
  EXPECT_TRUE(has(o, c + ": refused before starting: ")) << o.text;
  EXPECT_TRUE(has(o, "of memory (this machine has ")) << o.text;
  EXPECT_TRUE(has(o, "FE tube: ")) << o.text;
  EXPECT_TRUE(has(o, "Change [fem] refinement")) << o.text;
}

// A comparison is estimated as the sum of its runs; `straw check` shows the estimate and its parts.
TEST(GuardRails, CheckShowsAComparisonAsTheSumOfItsRuns) {
  const Output ok = straw("check " + source + "/cases/paper/compare.toml");
  EXPECT_EQ(ok.status, 0) << ok.text;
  EXPECT_TRUE(has(ok, "estimate for `straw compare`: ")) << ok.text;
  EXPECT_TRUE(has(ok, "DEM quasi-static ")) << ok.text;
  EXPECT_TRUE(has(ok, "FE tube ")) << ok.text;
  EXPECT_TRUE(has(ok, "convergence studies ")) << ok.text;
}

// The estimate against measured CPU time, on cases the constants were not taken from: the paper
// straw (contact topology, 12 720 bonds summed in 53 interfaces) explicit and quasi-static at a
// quarter of its increment; the FE tube's unknowns at Q3 against the mesh deal.II builds.
TEST(GuardRails, EstimatesAreWithinAFactorOfThreeOfMeasuredRuns) {
  Scratch s;
  const std::string fine = s.edited("cases/paper/bending.toml", "s/^record_every_mm = 0.002/record_every_mm = 0.0005/",
                                    "fine.toml");
  struct Run {
    std::string args, summary;
  };
  const std::vector<Run> runs = {
      {"dem " + source + "/cases/paper/bending.toml --method explicit --quiet", "out_explicit"},
      {"dem " + fine + " --method quasi_static --quiet", "out_quasi_static"},
  };
  for (const Run& r : runs) {
    const double before = children_cpu_s();
    const Output o = straw(r.args + " --out " + (s.dir / r.summary).string());
    const double cpu = children_cpu_s() - before;
    ASSERT_EQ(o.status, 0) << o.text;
    std::ifstream in(s.dir / r.summary / "summary.json");
    const double estimate = nlohmann::json::parse(in).at("estimated_cpu_s").get<double>();
    EXPECT_GT(estimate, cpu / 3) << r.args << ": estimate " << estimate << " s, measured " << cpu << " s CPU";
    EXPECT_LT(estimate, cpu * 3) << r.args << ": estimate " << estimate << " s, measured " << cpu << " s CPU";
  }
#ifdef STRAW_TEST_FEM
  const std::string q3 = s.edited("cases/paper/fe_tube.toml", "s/^degree = 2/degree = 3/", "q3.toml");
  const Output check = straw("check " + q3);
  const std::size_t at = check.text.find("FE tube: ");
  ASSERT_NE(at, std::string::npos) << check.text;
  const double estimated_dofs = std::stod(check.text.substr(at + 9));
  ASSERT_EQ(straw("fem " + q3 + " --out " + (s.dir / "fe").string()).status, 0);
  std::ifstream in(s.dir / "fe/summary.json");
  const double dofs = nlohmann::json::parse(in).at("dofs").get<double>();
  EXPECT_NEAR(estimated_dofs, dofs, 0.01 * dofs);  // "%.3g" in the message
#endif
}
