// The shared helpers of the case layer: the number formatter, the CSV line splitter and the
// parallel loop (their results must not depend on the thread count).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "cases/src/format.h"
#include "cases/src/parallel_for.h"
#include "cases/src/results.h"

using namespace straw;

TEST(Format, AgreesWithPrintfConversions) {
  char b[64];
  for (double v : {0.0, -0.0, 1.8548, -4.2091, 9.48e9, 1.23456789e-7, 123456.789}) {
    std::snprintf(b, sizeof b, "%.4f", v);
    EXPECT_EQ(format_fixed(v, 4), b);
    std::snprintf(b, sizeof b, "%+.2f", v);
    EXPECT_EQ(format_fixed(v, 2, Sign::always), b);
    std::snprintf(b, sizeof b, "%.6g", v);
    EXPECT_EQ(format_significant(v, 6), b);
    std::snprintf(b, sizeof b, "%+.5g", v);
    EXPECT_EQ(format_significant(v, 5, Sign::always), b);
    std::snprintf(b, sizeof b, "%.3e", v);
    EXPECT_EQ(format_scientific(v, 3), b);
  }
}

TEST(Format, ShortWritesExponentsAsSourceCodeDoes) {
  EXPECT_EQ(format_short(2.11), "2.11");
  EXPECT_EQ(format_short(9.48e9), "9.48e9");
  EXPECT_EQ(format_short(4.67e9), "4.67e9");
  EXPECT_EQ(format_short(1e-5), "1e-5");
  EXPECT_EQ(format_short(-2.5e-12), "-2.5e-12");
  EXPECT_EQ(format_short(1e100), "1e100");
}

TEST(CsvLine, WrittenDialectKeepsEveryCharacter) {
  EXPECT_EQ(split_csv_line("a,b", CsvDialect::written), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(split_csv_line(" 1.5 ,\"x\"", CsvDialect::written), (std::vector<std::string>{" 1.5 ", "\"x\""}));
  EXPECT_EQ(split_csv_line("a,,", CsvDialect::written), (std::vector<std::string>{"a", "", ""}));
  EXPECT_EQ(split_csv_line(",", CsvDialect::written), (std::vector<std::string>{"", ""}));
}

TEST(CsvLine, HandWrittenDialectTrimsAndHonoursQuotes) {
  EXPECT_EQ(split_csv_line(" 1.5 , 2\t", CsvDialect::hand_written), (std::vector<std::string>{"1.5", "2"}));
  EXPECT_EQ(split_csv_line("\"run, first\",3", CsvDialect::hand_written),
            (std::vector<std::string>{"run, first", "3"}));
  EXPECT_EQ(split_csv_line("a,,", CsvDialect::hand_written), (std::vector<std::string>{"a", "", ""}));
}

TEST(CsvLine, TesterExportDialectUnquotesFieldsAndKeepsStrayQuotes) {
  // Bluehill quotes every number; semicolon exports with decimal commas; a stray quote stays in
  // its field so that the number check refuses it instead of reading 5.
  EXPECT_EQ(split_csv_line("\"0.10\",\"1,5\" , \" 3 \"", CsvDialect::tester_export),
            (std::vector<std::string>{"0.10", "1,5", "3"}));
  EXPECT_EQ(split_csv_line("0,5;0,01; 0,0002", CsvDialect::tester_export, ';'),
            (std::vector<std::string>{"0,5", "0,01", "0,0002"}));
  EXPECT_EQ(split_csv_line("5\",6", CsvDialect::tester_export), (std::vector<std::string>{"5\",6"}));
  EXPECT_EQ(split_csv_line("a\tb", CsvDialect::tester_export, '\t'), (std::vector<std::string>{"a", "b"}));
}

TEST(ParallelFor, EveryItemOnceAndTheSameResultForAnyThreadCount) {
  const std::size_t n = 1000;
  auto run = [&](int threads) {
    std::vector<double> out(n, 0.0);
    std::vector<std::atomic<int>> calls(n);
    parallel_for(n, threads, [&](std::size_t i) {
      ++calls[i];
      double s = 0;
      for (std::size_t k = 1; k <= i % 97 + 1; ++k) s += std::sin(static_cast<double>(i * k));
      out[i] = s;
    });
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(calls[i].load(), 1) << "item " << i;
    return out;
  };
  const std::vector<double> one = run(1);
  for (int t : {2, 3, 8}) EXPECT_EQ(run(t), one) << t << " threads";
  std::atomic<int> single{0};
  parallel_for(1, 4, [&](std::size_t) { ++single; });
  EXPECT_EQ(single.load(), 1);
  parallel_for(0, 4, [](std::size_t) { FAIL() << "no item to run"; });
}

TEST(ParallelFor, AnItemsErrorStopsTheLoopAndIsRethrown) {
  for (int threads : {1, 3}) {
    std::atomic<int> ran{0};
    EXPECT_THROW(parallel_for(10000, threads,
                              [&](std::size_t i) {
                                ++ran;
                                if (i == 5) throw std::runtime_error("item 5 failed");
                              }),
                 std::runtime_error);
    EXPECT_LT(ran.load(), 10000) << "items after the error are not handed out";
  }
}
