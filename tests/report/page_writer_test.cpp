#include "flip/report/page_writer.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"
#include "flip_test/text_file.hpp"

namespace flip::report {
namespace {

TEST(PageWriterTest, PagesUseRelativeAssetPathsAndTheirOwnDataScript) {
  const std::string top = pageHtml("a <b>", "index.data.js", 0);
  EXPECT_NE(top.find("<title>a &lt;b&gt;</title>"), std::string::npos);
  EXPECT_NE(top.find("src=\"assets/three.min.js\""), std::string::npos);
  EXPECT_NE(top.find("src=\"index.data.js\""), std::string::npos);
  const std::string nested = pageHtml("t", "x.data.js", 2);
  EXPECT_NE(nested.find("href=\"../../assets/report.css\""), std::string::npos);
  EXPECT_EQ(nested.find("http"), std::string::npos);  // nothing from the network
  // The data script comes before the page's script, which reads it.
  EXPECT_LT(nested.find("x.data.js"), nested.find("report.js"));
}

TEST(PageWriterTest, WritesThePageAndItsDataBesideIt) {
  const flip_test::TempDir temp("page_writer");
  ASSERT_TRUE(writePage(temp.path(), "runs/r1.html", "r1", {{"kind", "run"}, {"x", "</script>"}}));
  const std::string data = flip_test::slurp(temp / "runs" / "r1.data.js");
  EXPECT_EQ(data, "window.FLIP_REPORT = {\"kind\":\"run\",\"x\":\"</script>\"};\n");
  EXPECT_NE(flip_test::slurp(temp / "runs" / "r1.html").find("../assets/report.js"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(temp / "runs" / "r1.html.tmp"));
  // Nothing but the page and its data: no temporary file is left beside them.
  const auto entries = std::distance(std::filesystem::directory_iterator(temp / "runs"),
                                     std::filesystem::directory_iterator());
  EXPECT_EQ(entries, 2);
}

TEST(PageWriterTest, AMissingAssetIsNamed) {
  const flip_test::TempDir temp("page_writer_assets");
  std::filesystem::create_directories(temp / "src");
  for (const std::string& name : assetFiles()) {
    if (name != "uPlot.iife.min.js") std::ofstream(temp / "src" / name) << "x";
  }
  const Status s = writeAssets(temp / "src", temp / "out");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("uPlot.iife.min.js: missing"), std::string::npos);
  std::ofstream(temp / "src" / "uPlot.iife.min.js") << "x";
  EXPECT_TRUE(writeAssets(temp / "src", temp / "out"));
  EXPECT_TRUE(std::filesystem::exists(temp / "out" / "assets" / "uPlot.iife.min.js"));
}

}  // namespace
}  // namespace flip::report
