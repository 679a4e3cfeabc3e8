// Every example command of the READMEs works from a fresh clone (issue 14, item 2): the committed
// tree is cloned into a temporary folder (nothing beside it, no untracked files), every concrete
// `straw ...` command quoted in a README.md is collected, every input path it names must exist in
// the clone, and the commands that take seconds to a minute are run there in full.  The long runs
// (compare, calibrate, bench, the DEM paper straw) are checked by `straw check` on their case file
// instead: their inputs are in the clone and valid.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

int run(const std::string& cmd, std::string* output) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int st = ::pclose(p);
  *output = out;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::vector<std::string> words(const std::string& s) {
  std::stringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

/// A placeholder of the usage lines (CASE, DIR, N, TABLE.csv, S), not a concrete argument.
bool placeholder(const std::string& w) {
  const std::string stem = w.substr(0, w.find('.'));
  if (stem.empty()) return false;
  for (char c : stem)
    if (!(std::isupper(static_cast<unsigned char>(c)) || c == '_' || std::isdigit(static_cast<unsigned char>(c))))
      return false;
  return std::isupper(static_cast<unsigned char>(stem[0]));
}

struct Example {
  std::string readme;
  std::vector<std::string> args;  // after `straw`
};

/// Concrete `straw` commands quoted in the clone's READMEs (in `...` spans and code blocks).
std::vector<Example> examples(const fs::path& clone) {
  std::vector<Example> out;
  std::set<std::string> seen;
  for (const auto& e : fs::recursive_directory_iterator(clone)) {
    if (e.path().filename() != "README.md" || e.path().string().find("/.git/") != std::string::npos) continue;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    std::vector<std::string> spans;
    const std::regex code("`([^`\n]+)`");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), code); it != std::sregex_iterator(); ++it)
      spans.push_back((*it)[1]);
    std::stringstream lines(text);
    bool fence = false;
    for (std::string l; std::getline(lines, l);) {
      if (l.rfind("```", 0) == 0) fence = !fence;
      else if (fence) spans.push_back(l);
    }
    for (std::string s : spans) {
      for (const std::string sep : {" && ", "; "})  // one command of a chain
        if (s.find(sep) != std::string::npos) s = s.substr(s.rfind(sep) + sep.size());
      if (s.find(" #") != std::string::npos) s = s.substr(0, s.find(" #"));  // a shell comment
      auto w = words(s);
      std::size_t i = 0;
      while (i < w.size() && (w[i] == "time" || w[i].find('=') != std::string::npos)) ++i;
      if (i >= w.size() || !(w[i] == "straw" || w[i] == "build/compare/straw")) continue;
      std::vector<std::string> args(w.begin() + static_cast<long>(i) + 1, w.end());
      if (args.empty()) continue;
      bool concrete = true;
      for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string& a = args[k];
        const bool out_dir = k > 0 && (args[k - 1] == "--out" || args[k - 1] == "--json");
        if (a.find_first_of("[]|<>") != std::string::npos || a.find("...") != std::string::npos) concrete = false;
        std::stringstream parts(a);
        for (std::string part; std::getline(parts, part, '/');)
          if (placeholder(part) && !out_dir) concrete = false;
      }
      const std::string key = s.substr(s.find("straw"));
      if (concrete && seen.insert(key).second)
        out.push_back({fs::relative(e.path(), clone).string(), args});
    }
  }
  return out;
}

}  // namespace

TEST(Examples, EveryReadmeCommandRunsFromAFreshClone) {
  const fs::path tmp = fs::temp_directory_path() / ("straw_examples_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const fs::path clone = tmp / "straw";
  std::string out;
  // The commit checked out in the source tree (a worktree's HEAD, too), cloned afresh.
  ASSERT_EQ(run("git -C " + std::string(STRAW_SOURCE_DIR) + " rev-parse HEAD", &out), 0) << out;
  const std::string head = out.substr(0, out.find_first_of("\n"));
  ASSERT_EQ(run("git clone -q --no-hardlinks --no-checkout " + std::string(STRAW_SOURCE_DIR) + " " + clone.string() +
                    " && git -C " + clone.string() + " checkout -q " + head, &out), 0) << out;
  const auto list = examples(clone);
  ASSERT_GE(list.size(), 20u) << "expected the READMEs' example commands";
  // The commands straw has (a README may quote a misspelt one to show the error it gets).
  ASSERT_EQ(run(std::string(STRAW_BINARY) + " --help", &out), 0) << out;
  std::set<std::string> commands;
  {
    std::stringstream help(out);
    bool in = false;
    for (std::string l; std::getline(help, l);) {
      if (l.rfind("Subcommands:", 0) == 0) in = true;
      else if (in && l.empty()) break;
      else if (in) commands.insert(words(l).at(0));
    }
  }
  ASSERT_GE(commands.size(), 10u) << out;
  // Seconds to a minute: run in full when the example is a complete command (an input and, for
  // those that write, --out).
  const std::set<std::string> run_in_full = {"check", "beam", "anova", "synth", "diagnose"};
  const std::set<std::string> need_out = {"synth", "diagnose"};
  std::size_t ran = 0, checked = 0;
  for (const auto& x : list) {
    std::string line = "straw";
    for (const auto& a : x.args) line += " " + a;
    SCOPED_TRACE(x.readme + ": " + line);
    if (!commands.count(x.args[0]) || x.args.size() < 2) continue;  // a misspelt one shown as such, or prose
    const bool has_out = std::find(x.args.begin(), x.args.end(), "--out") != x.args.end();
    const bool full = run_in_full.count(x.args[0]) && (has_out || !need_out.count(x.args[0]));
    std::cout << (full ? "run:     " : "inputs:  ") << x.readme << ": " << line << "\n";
    // Inputs named by the command (repository paths) are in the clone.
    std::vector<std::string> args = x.args;
    for (std::size_t k = 0; k < args.size(); ++k) {
      const bool output = k > 0 && (args[k - 1] == "--out" || args[k - 1] == "--json");
      if (output) {
        args[k] = (tmp / ("out" + std::to_string(ran + checked) + "_" + std::to_string(k))).string();
        continue;
      }
      const std::string& a = args[k];
      if (a.find('/') != std::string::npos && a.rfind("out/", 0) != 0 && a.rfind("results/", 0) != 0 && a[0] != '/' &&
          a[0] != '-')
        EXPECT_TRUE(fs::exists(clone / a)) << a << " is not in a fresh clone";
    }
    std::string cmd = "cd " + clone.string() + " && timeout 300 " + STRAW_BINARY;
    if (full) {
      for (const auto& a : args) cmd += " '" + a + "'";
      ++ran;
    } else {
      // A long run: its case file (when it names one) must pass `straw check` in the clone.
      std::string case_file;
      for (const auto& a : args)
        if (a.size() > 5 && a.substr(a.size() - 5) == ".toml") case_file = a;
      if (case_file.empty()) continue;
      cmd += " check '" + case_file + "'";
      ++checked;
    }
    const int rc = run(cmd, &out);
    EXPECT_EQ(rc, 0) << cmd << "\n" << out;
  }
  EXPECT_GE(ran, 4u);
  EXPECT_GE(checked, 5u);
  std::cout << "README examples: " << ran << " run in full, " << checked << " checked (case file), of " << list.size()
            << "\n";
  fs::remove_all(tmp);
}
