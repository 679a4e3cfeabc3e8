// The sweep engine: results independent of --jobs, resume after SIGKILL without repeated runs,
// foreign results refused, failures reported with the run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "tests/calibration/sweep_test_model.h"

namespace fs = std::filesystem;
using namespace straw::calibration;

namespace {
std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("straw-test-sweep-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  return p.string();
}
std::set<std::string> finished(const std::string& dir) {
  std::set<std::string> s;
  if (!fs::exists(dir + "/runs")) return s;
  for (const auto& e : fs::directory_iterator(dir + "/runs")) {
    const std::string f = e.path().filename().string();
    if (f.size() > 5 && f.substr(f.size() - 5) == ".json") s.insert(f.substr(0, f.size() - 5));
  }
  return s;
}
std::vector<std::string> lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}
pid_t spawn_helper(const std::string& dir, int jobs, int delay_ms, int runs) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string j = std::to_string(jobs), d = std::to_string(delay_ms), r = std::to_string(runs);
    ::execl(SWEEP_HELPER, SWEEP_HELPER, dir.c_str(), j.c_str(), d.c_str(), r.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}
SweepOptions options(const std::string& dir, int jobs) {
  SweepOptions o;
  o.dir = dir;
  o.jobs = jobs;
  o.progress = false;
  return o;
}
}  // namespace

TEST(Sweep, ResultsDoNotDependOnJobs) {
  const auto a = fresh_dir("jobs1"), b = fresh_dir("jobs4");
  const auto r1 = run_sweep(sweep_test::runs(20), sweep_test::model("", 0), options(a, 1));
  const auto r4 = run_sweep(sweep_test::runs(20), sweep_test::model("", 2), options(b, 4));
  ASSERT_EQ(r1.results.size(), 20u);
  EXPECT_EQ(r1.results, r4.results);
  EXPECT_EQ(r1.executed, 20);
  for (const auto& id : finished(a)) {
    auto ja = nlohmann::json::parse(std::ifstream(a + "/runs/" + id + ".json"));
    auto jb = nlohmann::json::parse(std::ifstream(b + "/runs/" + id + ".json"));
    EXPECT_EQ(ja["result"], jb["result"]) << id;
    EXPECT_EQ(ja["parameters"], jb["parameters"]) << id;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Sweep, KilledSweepResumesWithIdenticalResultsAndNoRepeatedRuns) {
  const int n = 24;
  const auto dir = fresh_dir("killed");
  const pid_t pid = spawn_helper(dir, 2, 80, n);
  ASSERT_GT(pid, 0);
  // Kill it with SIGKILL once a few runs are stored.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (finished(dir).size() < 5 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the helper finished before it was killed";
  const auto done_before = finished(dir);
  ASSERT_GE(done_before.size(), 5u);
  ASSERT_LT(done_before.size(), static_cast<std::size_t>(n)) << "killed too late to test resuming";
  const std::size_t log_before = lines(dir + "/executions.log").size();

  // Resume in a new process.
  const pid_t again = spawn_helper(dir, 2, 0, n);
  ASSERT_EQ(::waitpid(again, &status, 0), again);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const auto log = lines(dir + "/executions.log");
  std::multiset<std::string> resumed(log.begin() + log_before, log.end());
  for (const auto& id : done_before) EXPECT_EQ(resumed.count(id), 0u) << id << " was finished and ran again";
  for (const auto& id : resumed) EXPECT_EQ(resumed.count(id), 1u) << id << " ran twice after resuming";
  EXPECT_EQ(resumed.size() + done_before.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(finished(dir).size(), static_cast<std::size_t>(n));
  for (const auto& e : fs::directory_iterator(dir + "/runs"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "stale " << e.path();

  // Identical to an uninterrupted sweep.
  const auto ref_dir = fresh_dir("reference");
  const auto ref = run_sweep(sweep_test::runs(n), sweep_test::model("", 0), options(ref_dir, 1));
  const auto resumed_all = run_sweep(sweep_test::runs(n), sweep_test::model("", 0), options(dir, 1));
  EXPECT_EQ(resumed_all.executed, 0);
  EXPECT_EQ(resumed_all.reused, n);
  EXPECT_EQ(resumed_all.results, ref.results);
  fs::remove_all(dir);
  fs::remove_all(ref_dir);
}

TEST(Sweep, RefusesAFolderOfAnotherSweep) {
  const auto dir = fresh_dir("foreign");
  run_sweep(sweep_test::runs(3), sweep_test::model("", 0), options(dir, 1));
  auto other = sweep_test::runs(3);
  other[1].parameters["x"] = 99.0;
  try {
    run_sweep(other, sweep_test::model("", 0), options(dir, 1));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("r-01.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("other parameters"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Sweep, FailureNamesTheRunAndKeepsFinishedRuns) {
  const auto dir = fresh_dir("failing");
  auto base = sweep_test::model("", 0);
  RunModel failing = [base](const nlohmann::json& p) {
    if (p["id"] == "r-04") throw std::runtime_error("bond broke");
    return base(p);
  };
  try {
    run_sweep(sweep_test::runs(8), failing, options(dir, 1));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run r-04"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bond broke"), std::string::npos) << e.what();
  }
  EXPECT_EQ(finished(dir).size(), 4u);  // one thread: r-00..r-03 done, r-04 failed, the rest not started
  const auto resumed = run_sweep(sweep_test::runs(8), base, options(dir, 2));
  EXPECT_EQ(resumed.reused, 4);
  EXPECT_EQ(resumed.executed, 4);
  fs::remove_all(dir);
}

TEST(Sweep, IdenticalParametersRunOnce) {
  const auto dir = fresh_dir("replicates");
  auto runs = sweep_test::runs(3);
  runs.push_back({"centre-2", runs[0].parameters});
  runs.push_back({"centre-3", runs[0].parameters});
  const auto out = run_sweep(runs, sweep_test::model(dir + "/log", 0), options(dir, 2));
  EXPECT_EQ(out.executed, 3);
  EXPECT_EQ(out.replicates, 2);
  EXPECT_EQ(out.results[3], out.results[0]);
  EXPECT_EQ(lines(dir + "/log").size(), 3u);
  fs::remove_all(dir);
}
