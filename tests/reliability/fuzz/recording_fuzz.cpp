// Fuzz harness: the recording readers (plain CSV, Instron Bluehill, semicolon/decimal comma).
// Input: byte 0 = options (bit 0: skip_bad_rows), the rest = the file's content, read through the
// same format detection as `straw diagnose`.  The seed corpus holds files of all three formats, so
// every reader is reached (STRAW_FUZZ_STATS=1 prints how many inputs each format parsed).
// Any input must either give a recording that satisfies the readers' contract (at least 3 samples,
// all finite, time strictly increasing, rows skipped only when asked to) or raise
// straw::InputError; any other exception, a crash, a hang or a sanitizer report is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cases/src/case_file.h"
#include "compare/diagnosis/recording.h"
#include "compare/diagnosis/series.h"

namespace {

struct Stats {
  long parsed[3] = {0, 0, 0};
  long rejected = 0;
  ~Stats() {
    if (std::getenv("STRAW_FUZZ_STATS"))
      std::fprintf(stderr, "recording fuzz: parsed plain %ld, bluehill %ld, semicolon %ld; rejected %ld\n",
                   parsed[0], parsed[1], parsed[2], rejected);
  }
};
Stats stats;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "recording contract violated: %s\n", what);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  straw::diagnosis::ReadOptions options;
  options.skip_bad_rows = data[0] & 1;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const auto r = straw::diagnosis::parse_recording(text, "fuzz.csv", options);
    check(r.size() >= 3, "fewer than 3 samples");
    check(r.displacement_m.size() == r.size() && r.force_N.size() == r.size(), "column sizes differ");
    for (std::size_t i = 0; i < r.size(); ++i) {
      check(std::isfinite(r.time_s[i]) && std::isfinite(r.displacement_m[i]) && std::isfinite(r.force_N[i]),
            "non-finite sample");
      check(i == 0 || r.time_s[i] > r.time_s[i - 1], "time not increasing");
    }
    check(options.skip_bad_rows || r.skipped.empty(), "rows skipped without skip_bad_rows");
    const auto segments = straw::diagnosis::detect_segments(r.time_s, r.displacement_m, r.size());
    std::size_t next = 0;
    for (const auto& s : segments) {
      check(s.begin == next && s.end > s.begin && s.end <= r.size(), "segments do not tile the samples");
      next = s.end;
    }
    check(next == r.size(), "segments do not cover the samples");
    ++stats.parsed[static_cast<int>(r.format)];
  } catch (const straw::InputError& e) {
    if (std::getenv("STRAW_FUZZ_VERBOSE")) std::fprintf(stderr, "%s\n", e.what());
    ++stats.rejected;  // expected for bad input
  }
  return 0;
}
