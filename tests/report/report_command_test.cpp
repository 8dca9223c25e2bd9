#include "flip/report/report_command.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "flip_test/temp_dir.hpp"
#include "flip_test/text_file.hpp"
#include "run_dir_fixture.hpp"

namespace flip::report {
namespace {

ReportOptions parsed(const std::vector<std::string>& args) {
  auto p = parseReportCommandLine(args);
  EXPECT_TRUE(p) << (p ? "" : p.error().message);
  return std::get<ReportOptions>(*p);
}

TEST(ReportCommandTest, SeveralDirectoriesNeedAnOutputDirectory) {
  const auto p = parseReportCommandLine({"a", "b"});
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("--out is needed"), std::string::npos);
  EXPECT_FALSE(parseReportCommandLine({}));
  EXPECT_EQ(parsed({"a", "--png", "--no-replay"}).replay, false);
}

TEST(ReportCommandTest, EveryBadInputIsListedWithExitTwoAndNothingIsWritten) {
  const flip_test::TempDir temp("report_bad");
  std::filesystem::create_directories(temp / "empty");
  testing::writeRunDir(temp / "good");
  ReportOptions o = parsed({(temp / "missing").string(), (temp / "empty").string(),
                            (temp / "good").string(), "--out", (temp / "out").string()});
  std::ostringstream out, err;
  EXPECT_EQ(runReportCommand(o, out, err), 2);
  EXPECT_NE(err.str().find("missing: not a directory"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("empty: neither a run directory"), std::string::npos) << err.str();
  EXPECT_FALSE(std::filesystem::exists(temp / "out"));
}

TEST(ReportCommandTest, TheReportIsNotWrittenIntoAnInputDirectory) {
  const flip_test::TempDir temp("report_into_input");
  testing::writeRunDir(temp / "r1");
  ReportOptions o = parsed({(temp / "r1").string(), "--out", (temp / "r1").string()});
  std::ostringstream out, err;
  EXPECT_EQ(runReportCommand(o, out, err), 2);
  EXPECT_NE(err.str().find("that is an input directory"), std::string::npos) << err.str();
  EXPECT_FALSE(std::filesystem::exists(temp / "r1" / "index.html"));
}

TEST(ReportCommandTest, OneRunIsTheIndexPageAndSeveralGetAnOverview) {
  const flip_test::TempDir temp("report_pages");
  testing::writeRunDir(temp / "r1");
  testing::writeRunDir(temp / "again" / "r1");
  std::ostringstream out, err;
  ReportOptions one = parsed({(temp / "r1").string()});
  ASSERT_EQ(runReportCommand(one, out, err), 0) << err.str();
  EXPECT_TRUE(std::filesystem::exists(temp / "r1" / "report" / "index.html"));
  EXPECT_NE(flip_test::slurp(temp / "r1" / "report" / "index.data.js").find("\"kind\":\"run\""),
            std::string::npos);
  EXPECT_NE(out.str().find("report: "), std::string::npos);

  ReportOptions two = parsed({(temp / "r1").string(), (temp / "again" / "r1").string(), "--out",
                              (temp / "both").string()});
  ASSERT_EQ(runReportCommand(two, out, err), 0) << err.str();
  const std::string index = flip_test::slurp(temp / "both" / "index.data.js");
  EXPECT_NE(index.find("\"kind\":\"index\""), std::string::npos);
  EXPECT_NE(index.find("runs/r1.html"), std::string::npos);
  EXPECT_NE(index.find("runs/r1-2.html"), std::string::npos);  // same name, kept apart
  EXPECT_TRUE(std::filesystem::exists(temp / "both" / "runs" / "r1-2.data.js"));
  EXPECT_TRUE(std::filesystem::exists(temp / "both" / "assets" / "three.min.js"));
}

}  // namespace
}  // namespace flip::report
