// The bad-input corpus: every file under tests/reliability/bad_inputs/ states, in its first
// lines, the command to run on it and the error it must produce:
//   # command: check {file}            ({file} = this file, {dir} = its folder, {out} = a fresh folder)
//   # expect-line: 7                   (optional: the line the message must name)
//   # expect-field: [rig] span_mm      (the field the message must name)
//   # expect-message: must be > 0      (optional: a part of the message)
// (CSV and other formats use the same header with their own comment character: lines before the
// data starting with "#"; for a series the header is in a file named EXPECT next to series.toml,
// with `# named: FILE` for the file the message must name when it is not the folder itself, and
// every other file in and below that folder belongs to the entry.  Malformed recordings are such
// series folders, bad_inputs/recordings/<name>/, since `straw diagnose` reads a series folder and
// a recording keeps its bytes as a lab's export would have them.)
// The test runs `straw` and checks: non-zero exit, no crash (exit code < 128), the message names
// the file, the line and the field, and the output folder was not created (no partial results).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

struct Expectation {
  fs::path input;   // the file or series folder under test
  fs::path named;   // the file the message must name
  std::map<std::string, std::string> keys;
};

std::map<std::string, std::string> read_header(const fs::path& p) {
  std::map<std::string, std::string> keys;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) != 0) break;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(1, colon - 1), value = line.substr(colon + 1);
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t"));
      s.erase(s.find_last_not_of(" \t\r") + 1);
      return s;
    };
    keys[trim(key)] = trim(value);
  }
  return keys;
}

// A file in (or below) a folder holding an EXPECT belongs to that series entry.
bool inside_series(const fs::path& p, const fs::path& root) {
  for (fs::path d = p.parent_path(); d != root && d.has_relative_path(); d = d.parent_path())
    if (fs::exists(d / "EXPECT")) return true;
  return false;
}

std::vector<Expectation> corpus() {
  std::vector<Expectation> out;
  const fs::path root = fs::path(STRAW_SOURCE_DIR) / "tests/reliability/bad_inputs";
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const fs::path p = e.path();
    if (p.filename() == "EXPECT") {
      Expectation x{p.parent_path(), p.parent_path(), read_header(p)};
      if (x.keys.count("named")) x.named = p.parent_path() / x.keys["named"];
      out.push_back(x);
    } else if (!inside_series(p, root)) {
      out.push_back({p, p, read_header(p)});
    }
  }
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.input < b.input; });
  return out;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

}  // namespace

TEST(BadInputs, EveryEntryFailsCleanlyNamingFileLineAndField) {
  const auto entries = corpus();
  ASSERT_GE(entries.size(), 50u) << "the corpus must hold at least 50 malformed inputs";
  for (const auto& x : entries) {
    SCOPED_TRACE(x.input.string());
    ASSERT_TRUE(x.keys.count("command")) << "entry has no '# command:' header";
    const fs::path out = fs::temp_directory_path() / ("straw_bad_" + x.input.filename().string());
    fs::remove_all(out);
    std::string args = x.keys.at("command");
    args = replace_all(args, "{file}", x.input.string());
    args = replace_all(args, "{dir}", x.input.string());
    args = replace_all(args, "{out}", out.string());
    const std::string cmd = "timeout 60 " + std::string(STRAW_BINARY) + " " + args + " 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    std::array<char, 4096> buf{};
    while (fgets(buf.data(), buf.size(), pipe)) output += buf.data();
    const int status = pclose(pipe);
    ASSERT_TRUE(WIFEXITED(status)) << "crashed: " << output;
    const int code = WEXITSTATUS(status);
    EXPECT_NE(code, 0) << "accepted bad input: " << output;
    EXPECT_LT(code, 124) << "crash or hang (exit " << code << "): " << output;
    EXPECT_NE(output.find(x.named.string()), std::string::npos) << "message does not name the file: " << output;
    if (x.keys.count("expect-line"))
      EXPECT_NE(output.find(x.named.string() + ":" + x.keys.at("expect-line") + ":"), std::string::npos)
          << "message does not name line " << x.keys.at("expect-line") << ": " << output;
    if (x.keys.count("expect-field"))
      EXPECT_NE(output.find(x.keys.at("expect-field")), std::string::npos)
          << "message does not name the field: " << output;
    if (x.keys.count("expect-message"))
      EXPECT_NE(output.find(x.keys.at("expect-message")), std::string::npos) << output;
    EXPECT_FALSE(fs::exists(out)) << "partial results written to " << out;
    fs::remove_all(out);
  }
}
