#include "compare/calibration/sweep.h"

#include "cases/src/progress.h"
#include "cases/src/run_budget.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cases/src/parallel_for.h"
#include "cases/src/results.h"

namespace straw::calibration {

namespace fs = std::filesystem;

std::string run_file(const std::string& dir, const std::string& id) { return dir + "/runs/" + id + ".json"; }

namespace {

void check_id(const std::string& id) {
  if (id.empty()) throw std::invalid_argument("sweep: empty run id");
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      throw std::invalid_argument("sweep: run id '" + id + "' has a character not allowed in file names");
}

// A finished run on disk, or nothing.  A file that does not parse was not written by us
// (ours are renamed into place whole): it is an error, not silently redone.
std::optional<nlohmann::json> load_finished(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a valid run result (" + std::string(e.what()) +
                             "); remove it to have the run redone");
  }
}

// Temporary files left by a process killed between write and rename.
void remove_stale_temporaries(const std::string& runs_dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(runs_dir, ec))
    if (e.path().filename().string().find(".json.tmp.") != std::string::npos) fs::remove(e.path(), ec);
}

// The sweep's progress as every long stage shows it (cases/src/progress.h: a header, percent,
// elapsed and ETA; plain lines when stderr is no terminal), from any worker thread.
class ProgressBar {
 public:
  ProgressBar(bool enabled, const std::string& label, int total)
      : progress_(label, enabled, std::to_string(total) + " runs"), total_(total) {}
  void update(int done, int reused) {
    std::lock_guard<std::mutex> lock(mutex_);
    progress_.update(total_ ? static_cast<double>(done) / total_ : 1.0,
                     std::to_string(done) + "/" + std::to_string(total_) + " runs (" + std::to_string(reused) +
                         " reused)");
    if (done == total_) progress_.done(std::to_string(total_) + " runs, " + std::to_string(reused) + " reused");
  }

 private:
  Progress progress_;
  int total_;
  std::mutex mutex_;
};

/// Replicates: a run with the same parameters as an earlier one is served by that one
/// (`source[i]`: the run that serves run i).
struct Replicates {
  std::vector<int> source;
  int count = 0;
};
Replicates find_replicates(const std::vector<SweepRun>& runs, bool share_identical) {
  Replicates r;
  r.source.resize(runs.size());
  std::map<std::string, int> first_of;
  std::map<std::string, int> ids;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    check_id(runs[i].id);
    if (!ids.emplace(runs[i].id, static_cast<int>(i)).second)
      throw std::invalid_argument("sweep: run id '" + runs[i].id + "' appears twice");
    const std::string key = runs[i].parameters.dump();
    auto [it, inserted] = first_of.emplace(key, static_cast<int>(i));
    r.source[i] = share_identical ? it->second : static_cast<int>(i);
    if (r.source[i] != static_cast<int>(i)) ++r.count;
  }
  return r;
}

/// What is already done (stored under DIR/runs) and what is still to do.
struct Finished {
  std::vector<int> pending;
  int reused = 0, unique = 0;
};
Finished finished_runs(const std::vector<SweepRun>& runs, const std::vector<int>& source, const std::string& dir) {
  Finished f;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (source[i] != static_cast<int>(i)) continue;
    ++f.unique;
    const std::string path = run_file(dir, runs[i].id);
    if (auto done = load_finished(path)) {
      if (!done->contains("parameters") || (*done)["parameters"] != runs[i].parameters)
        throw std::runtime_error(path + ": this finished run has other parameters than the sweep asks for (" +
                                 (done->contains("parameters") ? (*done)["parameters"].dump() : "none") + " vs " +
                                 runs[i].parameters.dump() + "); use another --out folder");
      ++f.reused;
      continue;
    }
    f.pending.push_back(static_cast<int>(i));
  }
  return f;
}

/// Guard rails (cases/src/run_budget.h): the runs still to do, estimated and refused together.
void check_sweep_budget(const std::vector<SweepRun>& runs, const std::vector<int>& pending, const SweepOptions& o) {
  RunEstimate total;
  std::string first;
  for (int i : pending) {
    const RunEstimate e = o.estimate(runs[i].parameters);
    if (first.empty()) first = e.what;
    total += e;
  }
  total.seconds /= std::max(1, o.jobs);
  total.what = std::to_string(pending.size()) + " " + o.label + " runs over " + std::to_string(o.jobs) +
               " jobs (the first: " + first + ")";
  check_run_budget(o.case_path, total, o.force);
}

/// Every run's result in the order given, read from the store (a replicate from the run that serves it).
std::vector<nlohmann::json> stored_results(const std::vector<SweepRun>& runs, const std::vector<int>& source,
                                           const std::string& dir) {
  std::vector<nlohmann::json> results(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string path = run_file(dir, runs[source[i]].id);
    auto r = load_finished(path);
    if (!r) throw std::runtime_error(path + ": missing after the sweep (did another rank fail?)");
    results[i] = (*r)["result"];
  }
  return results;
}

}  // namespace

SweepOutcome run_sweep(const std::vector<SweepRun>& runs, const RunModel& model, const SweepOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.dir.empty()) throw std::invalid_argument("sweep: no output folder");
  if (o.jobs < 1) throw std::invalid_argument("sweep: --jobs must be at least 1");
  const std::string runs_dir = o.dir + "/runs";
  make_directories(runs_dir);
  const Distribution& dist = o.distribution;
  if (dist.rank == 0) remove_stale_temporaries(runs_dir);
  if (dist.barrier) dist.barrier();

  SweepOutcome out;
  const Replicates replicates = find_replicates(runs, o.share_identical);
  const std::vector<int>& source = replicates.source;
  out.replicates = replicates.count;
  const Finished finished = finished_runs(runs, source, o.dir);
  const int reused = finished.reused;
  out.reused = reused;
  // Every rank must see the same finished set before any rank writes, so that the partition agrees.
  if (dist.barrier) dist.barrier();
  std::vector<int> mine;
  for (std::size_t k = 0; k < finished.pending.size(); ++k)
    if (static_cast<int>(k % dist.size) == dist.rank) mine.push_back(finished.pending[k]);
  if (o.estimate && dist.rank == 0) check_sweep_budget(runs, finished.pending, o);

  ProgressBar bar(o.progress && dist.rank == 0, o.label,
                  dist.size == 1 ? finished.unique : static_cast<int>(mine.size()) + reused);
  std::atomic<int> done{reused}, executed{0};
  std::string first_error;
  bar.update(done, reused);
  // Each run's record is stored as soon as it finishes: an interrupted sweep resumes from them.
  auto run_one = [&](std::size_t k) {
    const SweepRun& run = runs[mine[k]];
    try {
      const auto r0 = std::chrono::steady_clock::now();
      nlohmann::json result = model(run.parameters);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
      nlohmann::json record = {{"id", run.id},
                               {"parameters", run.parameters},
                               {"result", std::move(result)},
                               {"timing", {{"wall_s", wall}}}};
      write_json(run_file(o.dir, run.id), record);
      ++executed;
      bar.update(++done, reused);
    } catch (const std::exception& e) {
      throw std::runtime_error("run " + run.id + " (" + run.parameters.dump() + ") failed: " + e.what());
    }
  };
  try {
    parallel_for(mine.size(), o.jobs, run_one);
  } catch (const std::exception& e) {
    first_error = e.what();
  }
  out.executed = executed;
  if (dist.barrier) dist.barrier();
  if (!first_error.empty())
    throw std::runtime_error(o.label + ": " + first_error + " (" + std::to_string(done.load()) +
                             " runs are stored in " + runs_dir + "; rerunning resumes)");

  if (dist.rank == 0) out.results = stored_results(runs, source, o.dir);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace straw::calibration
