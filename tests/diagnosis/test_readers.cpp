// Readers of recordings and series: formats as labs export them, and every bad input an error
// naming file, line and field (or, when asked, a skipped and counted row).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cases/src/case_file.h"
#include "compare/diagnosis/recording.h"
#include "compare/diagnosis/series.h"
#include "compare/diagnosis/synth.h"

using namespace straw;
using namespace straw::diagnosis;
namespace fs = std::filesystem;

namespace {

std::string error_of(const std::string& text, const ReadOptions& o = {}) {
  try {
    parse_recording(text, "rec.csv", o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("straw_test_" + name + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

// The real recordings kept in the repository (cases/recordings/brace_root_1267/data/README.md).
fs::path brace_root_data() { return fs::path(STRAW_SOURCE_DIR) / "cases/recordings/brace_root_1267/data"; }

}  // namespace

TEST(Readers, PlainCsvInSi) {
  const auto r = parse_recording("time_s,displacement_mm,force_N\n0,0,0.1\n0.5,0.01,0.2\n1,0.02,0.35\n", "a.csv");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r.format, Format::plain);
  EXPECT_DOUBLE_EQ(r.displacement_m[1], 1e-5);
  EXPECT_DOUBLE_EQ(r.force_N[2], 0.35);
}

TEST(Readers, PlainErrorsNameLineAndField) {
  const std::string h = "time_s,displacement_mm,force_N\n0,0,0.1\n0.5,0.01,0.2\n";
  EXPECT_NE(error_of(h + "1,0.02,abc\n").find("rec.csv:4: force_N: not a finite number"), std::string::npos)
      << error_of(h + "1,0.02,abc\n");
  EXPECT_NE(error_of(h + "1,nan,0.3\n").find("rec.csv:4: displacement_mm"), std::string::npos);
  EXPECT_NE(error_of(h + "0.4,0.02,0.3\n").find("rec.csv:4: time_s: time not increasing"), std::string::npos);
  EXPECT_NE(error_of(h + "1,0.02\n").find("rec.csv:4: expected 3 fields"), std::string::npos);
  EXPECT_NE(error_of("t,d,f\n0,0,0\n").find("rec.csv:1: expected the header"), std::string::npos);
}

TEST(Readers, SkipBadRowsCountsEveryOne) {
  const std::string text = "time_s,displacement_mm,force_N\n0,0,0.1\n0.5,0.01,NaN\n0,0.01,0.2\n"
                           "1,0.02,0.3\n1.5,0.03,0.4\n";
  const auto r = parse_recording(text, "a.csv", ReadOptions{true});
  EXPECT_EQ(r.size(), 3u);
  ASSERT_EQ(r.skipped.size(), 2u);
  EXPECT_EQ(r.skipped[0].line, 3);
  EXPECT_EQ(r.skipped[1].line, 4);
}

TEST(Readers, BluehillExport) {
  const std::string text =
      "General : Start date,\"2020-09-02\"\nSpecimen notes : Genotype and WR,\"1267 P2 W1 1\"\n"
      "Maximum Load : Maximum Load,\"6.95912\",N\n\nTime,Extension,Load\n(s),(mm),(N)\n"
      "\"0.00000\",\"0.00000\",\"0.37230\"\n\"0.10000\",\"0.00011\",\"0.37353\"\n"
      "\"0.20000\",\"0.00063\",\"0.38242\"\n";
  const auto r = parse_recording(text, "b.csv");
  EXPECT_EQ(r.format, Format::bluehill);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r.force_N[0], 0.37230);
  EXPECT_DOUBLE_EQ(r.displacement_m[2], 0.63e-6);
  EXPECT_EQ(r.metadata.at("Specimen notes : Genotype and WR"), "1267 P2 W1 1");
  std::string bad = text;
  bad.replace(bad.find("(N)"), 3, "(lbf)");
  EXPECT_NE(error_of(bad).find("rec.csv:6: Load: unknown unit 'lbf'"), std::string::npos) << error_of(bad);
}

TEST(Readers, RealBluehillSample) {
  const fs::path f = brace_root_data() / "Specimen_RawData_1.csv";
  ASSERT_TRUE(fs::exists(f)) << "the repository's recording is missing: " << f;
  const auto r = read_recording(f.string());
  EXPECT_EQ(r.format, Format::bluehill);
  EXPECT_EQ(r.size(), 1143u - 10u);  // the header block, blank line, names and units rows
  EXPECT_DOUBLE_EQ(r.force_N.front(), 0.37230);
  EXPECT_DOUBLE_EQ(r.force_N.back(), 6.60741);
}

TEST(Readers, SemicolonDecimalCommaLatin1) {
  const std::string text =
      "Pr\xfc"
      "fzeit;Standardweg;Standardkraft [kN]\ns;mm;\n0;0;0,0001\n0,5;0,01;0,0002\n1;0,02;0,00035\n";
  const auto r = parse_recording(text, "z.txt");
  EXPECT_EQ(r.format, Format::semicolon);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r.force_N[2], 0.35, 1e-12);
  EXPECT_NEAR(r.time_s[1], 0.5, 1e-15);
  EXPECT_NE(error_of("Zeit;Weg;Kraft\ns;mm;N\n0;0;0,1\n0,5;x;0,2\n").find("rec.csv:4: Weg"), std::string::npos);
  EXPECT_NE(error_of("Zeit;Weg;Kraft\n0;0;0,1\n").find("no unit"), std::string::npos);
}

TEST(Readers, GeneratorFormatsRoundTrip) {
  SynthOptions o;
  o.specimens = 1;
  const auto s = synthesize(o);
  const Recording& a = s.series.tests[0].recording;
  for (const auto& text : {to_bluehill_csv(a), to_semicolon_csv(a), to_plain_csv(a)}) {
    const auto b = parse_recording(text, "x");
    ASSERT_EQ(b.size(), a.size());
    for (std::size_t i = 0; i < a.size(); i += 37) {
      EXPECT_NEAR(b.force_N[i], a.force_N[i], 1e-8);
      EXPECT_NEAR(b.displacement_m[i], a.displacement_m[i], 1e-11);
    }
  }
}

TEST(Series, ReadsAndChecks) {
  const fs::path d = temp_dir("series");
  write(d / "r1.csv", "time_s,displacement_mm,force_N\n" + [] {
    std::string t;
    for (int i = 0; i < 50; ++i)
      t += std::to_string(0.1 * i) + "," + std::to_string(0.01 * i) + "," + std::to_string(0.1 + 0.3 * i) + "\n";
    return t;
  }());
  const std::string good =
      "[series]\nname = \"s\"\n[[specimen]]\nid = \"A\"\nouter_diameter_mm = 4\nwall_thickness_mm = 0.4\n"
      "length_mm = 81\n[[test]]\nspecimen = \"A\"\nfile = \"r1.csv\"\nspan_mm = 50\nindenter_diameter_mm = 8\n"
      "crosshead_speed_mm_per_min = 10\nprotocol = \"load\"\n";
  write(d / "series.toml", good);
  const Series s = read_series(d.string());
  ASSERT_EQ(s.tests.size(), 1u);
  EXPECT_DOUBLE_EQ(s.tests[0].span_m, 0.05);
  ASSERT_FALSE(s.tests[0].segments.empty());
  EXPECT_EQ(s.tests[0].segments[0].kind, "loading");

  auto err = [&](const std::string& text) {
    write(d / "series.toml", text);
    try {
      read_series(d.string());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err(good + "[rig]\nspan_mm = 3\n").find("series.toml:15: rig: unknown top-level section"),
            std::string::npos)
      << err(good + "[rig]\nspan_mm = 3\n");
  std::string typo = good;
  typo.replace(typo.find("span_mm"), 7, "spam_mm");
  // The misspelt key itself, at its own line, with the key it resembles (issue 14.3; it was
  // reported as "span_mm: required value is missing" at the table's line).
  EXPECT_NE(
      err(typo).find("series.toml:11: [test[0]] spam_mm: unknown key; did you mean span_mm? (required, not given)"),
      std::string::npos)
      << err(typo);
  std::string extra = good + "colour = \"red\"\n";
  EXPECT_NE(err(extra).find("series.toml:15: [test[0]] colour: unknown key"), std::string::npos) << err(extra);
  std::string who = good;
  who.replace(who.find("specimen = \"A\""), 14, "specimen = \"B\"");
  EXPECT_NE(err(who).find("no [[specimen]] with id 'B'"), std::string::npos);
  std::string nofile = good;
  nofile.replace(nofile.find("r1.csv"), 6, "r9.csv");
  EXPECT_NE(err(nofile).find("series.toml:10: [test[0]] file: recording not found"), std::string::npos) << err(nofile);
  std::string wall = good;
  wall.replace(wall.find("0.4"), 3, "2.5");
  EXPECT_NE(err(wall).find("wall_thickness_mm: twice the wall"), std::string::npos);
  fs::remove_all(d);
}

TEST(Series, SegmentsOfCycles) {
  std::vector<double> t, u;
  auto add = [&](double to, int n) {
    const double from = u.empty() ? 0 : u.back();
    for (int i = 1; i <= n; ++i) {
      t.push_back(t.empty() ? 0 : t.back() + 0.1);
      u.push_back(from + (to - from) * i / n);
    }
  };
  add(1, 40);
  add(1, 30);  // hold
  add(0.1, 40);
  add(2, 60);
  add(0.1, 60);
  const auto seg = detect_segments(t, u, t.size());
  ASSERT_EQ(seg.size(), 5u);
  EXPECT_EQ(seg[0].label(), "loading");
  EXPECT_EQ(seg[1].label(), "hold");
  EXPECT_EQ(seg[2].label(), "unloading");
  EXPECT_EQ(seg[3].label(), "cycle 2 reloading");
  EXPECT_EQ(seg[4].label(), "cycle 2 unloading");
}
