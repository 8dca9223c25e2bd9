#include "flip/report/csv_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "flip_test/temp_dir.hpp"

namespace flip::report {
namespace {

TEST(CsvTableTest, SplitsQuotedFieldsWithCommasAndDoubledQuotes) {
  std::vector<std::string> f;
  splitCsvLine("a,\"b,c\",\"say \"\"hi\"\"\",,end\r", f);
  ASSERT_EQ(f.size(), 5u);
  EXPECT_EQ(f[1], "b,c");
  EXPECT_EQ(f[2], "say \"hi\"");
  EXPECT_EQ(f[3], "");
  EXPECT_EQ(f[4], "end");
}

TEST(CsvTableTest, ParsesNumbersAndRefusesText) {
  EXPECT_DOUBLE_EQ(*parseNumber("1.5e-3"), 1.5e-3);
  EXPECT_DOUBLE_EQ(*parseNumber(" +7 "), 7.0);
  EXPECT_TRUE(std::isnan(*parseNumber("nan")));
  EXPECT_FALSE(parseNumber("").has_value());
  EXPECT_FALSE(parseNumber("ok").has_value());
  EXPECT_FALSE(parseNumber("3x").has_value());
}

TEST(CsvTableTest, ColumnsByNameWithNaNForMissingFieldsAndAHalfWrittenLastLineLeftOut) {
  const CsvTable t = parseCsv("t,status,v\n0,ok,1\n0.1,ok,\n0.2,o");
  ASSERT_EQ(t.size(), 2u);
  const auto v = t.numbers("v");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0], 1.0);
  EXPECT_TRUE(std::isnan(v[1]));
  EXPECT_TRUE(t.numbers("missing").empty());
  EXPECT_EQ(*t.find("status"), 1u);
}

TEST(CsvTableTest, StreamsAFileAndRefusesOneOverTheLimit) {
  const flip_test::TempDir temp("csv");
  const auto file = temp / "a.csv";
  std::ofstream(file) << "x,y\n1,2\n3,4\n5";  // a last line being written
  int rows = 0;
  std::vector<std::string> header;
  ASSERT_TRUE(forEachCsvRow(
      file, [&](const std::vector<std::string>& h) { header = h; },
      [&](const std::vector<std::string>&) { ++rows; }));
  EXPECT_EQ(header, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(rows, 2);
  const auto too_big = readCsvFile(file, 4);
  ASSERT_FALSE(too_big);
  EXPECT_NE(too_big.error().message.find("a.csv"), std::string::npos);
  const auto missing = readCsvFile(temp / "none.csv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("none.csv: cannot read"), std::string::npos);
}

}  // namespace
}  // namespace flip::report
