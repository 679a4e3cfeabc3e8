// Fuzz harness: the series manifest (series.toml) and the recordings it names.
// The input is written as series.toml into a private temporary folder that also holds three fixed
// valid recordings, one per format: plain.csv, bluehill.csv, semicolon.txt (copies of the example
// recordings in cases/recordings/).  When the input contains a line "#@@", the part after it is
// written as fuzzed.csv as well, so a manifest can name a fuzzed recording.
// Inputs containing '/' or '\' are skipped: a fuzzed path could name /dev/zero or any file of the
// machine (and TOML escapes could spell such a path); paths are the data_dir tests' business.
// Any input must either give a Series satisfying read_series' contract or raise straw::InputError.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "cases/src/case_file.h"
#include "compare/diagnosis/series.h"

namespace fs = std::filesystem;

namespace {

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "series contract violated: %s\n", what);
    std::abort();
  }
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

struct Folder {
  fs::path dir;
  Folder() {
    std::string tmpl = (fs::temp_directory_path() / "straw_series_fuzz_XXXXXX").string();
    check(mkdtemp(tmpl.data()) != nullptr, "mkdtemp");
    dir = tmpl;
    const fs::path rec = fs::path(STRAW_SOURCE_DIR) / "cases/recordings";
    fs::copy_file(rec / "synthetic_null_101/S1_L30.csv", dir / "plain.csv");
    fs::copy_file(rec / "synthetic_concealed_303/S1_L30.csv", dir / "bluehill.csv");
    fs::copy_file(rec / "synthetic_concealed_202/S1_L30.txt", dir / "semicolon.txt");
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Folder folder;
  std::string text(reinterpret_cast<const char*>(data), size);
  if (text.find_first_of("/\\") != std::string::npos) return 0;
  std::error_code ec;
  fs::remove(folder.dir / "fuzzed.csv", ec);
  const auto cut = text.find("\n#@@");
  if (cut != std::string::npos) {
    const auto body = text.find('\n', cut + 1);
    write(folder.dir / "fuzzed.csv", body == std::string::npos ? "" : text.substr(body + 1));
    text.resize(cut + 1);
  }
  write(folder.dir / "series.toml", text);
  try {
    const auto s = straw::diagnosis::read_series(folder.dir.string());
    check(!s.specimens.empty() && !s.tests.empty(), "empty series accepted");
    check(s.tests_of_specimen.size() == s.specimens.size(), "tests_of_specimen size");
    std::size_t listed = 0;
    for (const auto& list : s.tests_of_specimen) {
      for (auto j : list) check(j < s.tests.size(), "test index");
      listed += list.size();
    }
    check(listed == s.tests.size(), "every test belongs to one specimen");
    for (const auto& t : s.tests) {
      check(t.specimen < s.specimens.size(), "specimen index");
      check(t.span_m > 0 && t.speed_m_per_s > 0 && t.indenter_diameter_m >= 0, "test geometry");
      check(t.analysed >= 10 && t.analysed <= t.recording.size(), "analysed range");
      std::size_t next = 0;
      for (const auto& g : t.segments) {
        check(g.begin == next && g.end > g.begin, "segments do not tile");
        next = g.end;
      }
      check(next == t.analysed, "segments do not cover the analysed samples");
    }
    for (const auto& sp : s.specimens) {
      check(sp.section.depth_m > 0 && sp.section.width_m > 0 && sp.section.wall_m >= 0 &&
                2 * sp.section.wall_m < sp.section.depth_m, "section");
      check(sp.section.second_moment() > 0 && sp.section.area() > 0, "section properties");
    }
  } catch (const straw::InputError& e) {
    if (std::getenv("STRAW_FUZZ_VERBOSE")) std::fprintf(stderr, "%s\n", e.what());
    // expected for bad input
  }
  return 0;
}
