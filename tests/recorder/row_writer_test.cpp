// RowWriter and writeFileAtomically: lines reach the file only whole and on flush, the flush
// period is kept, files are complete after close, and concurrent readers never see half a file.
#include "flip/recorder/row_writer.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <unistd.h>
#include <nlohmann/json.hpp>
#include "flip_test/seeded_random.hpp"

#include <atomic>
#include <charconv>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

namespace flip::recorder {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RowWriterTest, WritesTheHeaderAtOnceAndRowsOnlyWhenFlushed) {
  flip_test::TempDir dir("row_writer");
  auto w = RowWriter::open(dir.path() / "a.csv", "x,y");
  ASSERT_TRUE(w.ok()) << w.error().message;
  EXPECT_EQ(slurp(dir.path() / "a.csv"), "x,y\n");
  (*w)->append("1,2");
  (*w)->append("3,4");
  EXPECT_EQ(slurp(dir.path() / "a.csv"), "x,y\n");
  ASSERT_TRUE((*w)->flush().ok());
  EXPECT_EQ(slurp(dir.path() / "a.csv"), "x,y\n1,2\n3,4\n");
  EXPECT_EQ((*w)->lines(), 2u);
  (*w)->append("5,6");
  w = Error{"closed"};  // destroys the writer, which flushes
  EXPECT_EQ(slurp(dir.path() / "a.csv"), "x,y\n1,2\n3,4\n5,6\n");
}

TEST(RowWriterTest, OpenForAppendKeepsWholeLinesAndCutsAnUnfinishedOne) {
  flip_test::TempDir dir("row_writer");
  const auto path = dir.path() / "m.csv";
  uint64_t cut = 99;
  {
    auto w = RowWriter::openForAppend(path, "a,b", &cut);  // a new file: the header
    ASSERT_TRUE(w.ok());
    EXPECT_EQ(cut, 0u);
    (*w)->append("1,2");
  }
  std::ofstream(path, std::ios::app) << "3,";  // a write the kill interrupted
  {
    auto w = RowWriter::openForAppend(path, "a,b", &cut);
    ASSERT_TRUE(w.ok());
    EXPECT_EQ(cut, 2u);
    (*w)->append("3,4");
  }
  EXPECT_EQ(slurp(path), "a,b\n1,2\n3,4\n");
  // Nothing whole at all (a header cut short): started again with the header.
  std::ofstream(path, std::ios::trunc) << "a,";
  {
    auto w = RowWriter::openForAppend(path, "a,b", &cut);
    ASSERT_TRUE(w.ok());
    EXPECT_EQ(cut, 2u);
  }
  EXPECT_EQ(slurp(path), "a,b\n");
  // A symbolic link is not followed.
  std::filesystem::create_symlink(path, dir.path() / "link.csv");
  EXPECT_FALSE(RowWriter::openForAppend(dir.path() / "link.csv", "a,b").ok());
}

TEST(RowWriterTest, FlushIfDueKeepsThePeriod) {
  flip_test::TempDir dir("row_writer");
  auto w = std::move(RowWriter::open(dir.path() / "b.csv", "")).value();
  w->append("first");
  ASSERT_TRUE(w->flushIfDue(10.0, 1.0).ok());  // the first call always flushes
  EXPECT_EQ(w->bufferedBytes(), 0u);
  w->append("second");
  ASSERT_TRUE(w->flushIfDue(10.5, 1.0).ok());
  EXPECT_GT(w->bufferedBytes(), 0u);
  ASSERT_TRUE(w->flushIfDue(11.0, 1.0).ok());
  EXPECT_EQ(w->bufferedBytes(), 0u);
  EXPECT_EQ(slurp(dir.path() / "b.csv"), "first\nsecond\n");
}

TEST(RowWriterTest, ReportsAFileThatCannotBeCreated) {
  flip_test::TempDir dir("row_writer");
  const auto w = RowWriter::open(dir.path() / "missing" / "c.csv", "h");
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("missing/c.csv: cannot open"), std::string::npos);
}

TEST(RowWriterTest, ConcurrentReaderSeesOnlyCompleteRowsInOrder) {
  flip_test::TempDir dir("row_writer");
  const auto path = dir.path() / "rows.csv";
  auto w = std::move(RowWriter::open(path, "k,a,b,c")).value();
  std::atomic<bool> done{false};
  std::atomic<int> checks{0};
  std::atomic<bool> failed{false};
  std::string failure;  // written by the reader before it sets `failed` and stops
  std::thread reader([&] {
    while (!done.load() && !failed.load()) {
      const std::string text = slurp(path);
      std::istringstream lines(text);
      std::string line;
      std::getline(lines, line);
      if (line != "k,a,b,c") {
        failure = "header: '" + line + "'";
        failed = true;
        break;
      }
      long expected = 0;
      const size_t complete = text.rfind('\n');
      std::istringstream body(text.substr(0, complete + 1));
      std::getline(body, line);
      while (std::getline(body, line)) {
        std::ostringstream want;
        want << expected << ',' << expected * 2 << ',' << expected * 3 << ",padding-padding";
        if (line != want.str()) {
          failure = "row " + std::to_string(expected) + ": '" + line + "'";
          failed = true;
          break;
        }
        ++expected;
      }
      ++checks;
    }
  });
  for (long k = 0; k < 20000; ++k) {
    std::ostringstream row;
    row << k << ',' << k * 2 << ',' << k * 3 << ",padding-padding";
    w->append(row.str());
    if (k % 97 == 0) {
      EXPECT_TRUE(w->flush().ok());
    }
  }
  EXPECT_TRUE(w->flush().ok());
  while (checks.load() < 3 && !failed.load()) std::this_thread::yield();
  done = true;
  reader.join();
  EXPECT_EQ(failure, "");
}

TEST(WriteFileAtomicallyTest, ReaderSeesTheOldOrTheNewFileNeverAMix) {
  flip_test::TempDir dir("row_writer");
  const auto path = dir.path() / "progress.json";
  ASSERT_TRUE(writeFileAtomically(path, "{\"n\": 0}\n").ok());
  std::atomic<bool> done{false};
  std::string failure;
  int reads = 0;
  std::thread reader([&] {
    while (!done.load() && failure.empty()) {
      const std::string text = slurp(path);
      const auto j = nlohmann::json::parse(text, nullptr, false);
      if (j.is_discarded() || !j.contains("n")) failure = "unparsable: '" + text + "'";
      ++reads;
    }
  });
  std::mt19937_64 rng = flip_test::seededRng(9);
  for (int n = 1; n < 400; ++n) {
    nlohmann::json j;
    j["n"] = n;
    j["pad"] = std::string(rng() % 3000, 'x');  // lengths vary, so a torn file would show
    EXPECT_TRUE(writeFileAtomically(path, j.dump()).ok());
  }
  done = true;
  reader.join();
  EXPECT_EQ(failure, "");
  EXPECT_GT(reads, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(path))["n"], 399);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "progress.json");  // no temporary left behind
  }
}

TEST(FormatNumberTest, RoundTripsFiniteValuesAndSpellsNonFiniteOnes) {
  std::mt19937_64 rng = flip_test::seededRng(4);
  std::uniform_real_distribution<double> exponent(-30.0, 30.0);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    const std::string text = formatNumber(v);
    double back = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), back);
    ASSERT_EQ(back, v) << text;
  }
  EXPECT_EQ(formatNumber(std::nan("")), "nan");
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(CsvLine().add(1).add(2.5).add("ok").add(uint64_t{7}).str(), "1,2.5,ok,7");
}

}  // namespace
}  // namespace flip::recorder
