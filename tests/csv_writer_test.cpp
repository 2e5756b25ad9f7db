// CSV output: doubles round-trip exactly, no locale effects, partial files marked.
#include "experiments/csv_writer.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/test_util.h"

using namespace handsim;

TEST(CsvWriter, DoublesRoundTripExactly) {
  test::Rng rng(5);
  for (int i = 0; i < 10000; ++i) {
    const double v = rng.uniform(-1, 1) * std::pow(10.0, rng.uniform(-300, 300));
    EXPECT_EQ(std::strtod(formatDouble(v).c_str(), nullptr), v);
  }
  EXPECT_EQ(formatDouble(0.1), "0.1");
  EXPECT_EQ(formatDouble(NAN), "nan");
}

TEST(CsvWriter, DecimalPointIgnoresLocale) {
  // a comma-decimal locale, if installed, must not change the output
  if (std::setlocale(LC_ALL, "de_DE.UTF-8") || std::setlocale(LC_ALL, "fr_FR.UTF-8")) {
    EXPECT_EQ(formatDouble(1.5), "1.5");
  }
  std::setlocale(LC_ALL, "C");
  EXPECT_EQ(formatDouble(1.5), "1.5");
}

TEST(CsvWriter, FinishRenamesAbandonKeepsPartial) {
  const std::string dir = testing::TempDir() + "/csv_writer_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    CsvWriter w(dir + "/ok.csv", {"time_s", "x_m"});
    w.row({0.0, 1.25});
    EXPECT_FALSE(std::filesystem::exists(dir + "/ok.csv"));
    w.finish();
  }
  std::ifstream in(dir + "/ok.csv");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "time_s,x_m\n0,1.25\n");
  {
    CsvWriter w(dir + "/bad.csv", {"time_s"});
    w.row({0.5});
    EXPECT_THROW(w.row({1, 2}), std::runtime_error);
    EXPECT_EQ(w.abandon(), dir + "/bad.partial.csv");
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/bad.partial.csv"));
}
