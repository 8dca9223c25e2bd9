// The report as a user sees it: a real smoke20 flight (one process per agent) and a sweep made by
// flip_sweep, reported by flip_report (report_browser_fixture.cpp) and opened from disk in
// headless Chromium (Debian's chromium, driven over the DevTools pipe). Checks: no console error or
// warning, no request but the report's own files, the replay plays, screenshots and --png figures
// are not blank, the sweep page lists every cell and links every run's page.
#include "flip/report/base64.hpp"
#include "flip/report/browser.hpp"
#include "flip/report/figures.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <memory>

#include "flip_test/text_file.hpp"

namespace flip::report {
namespace {

namespace fs = std::filesystem;

// The fixture (report_browser_fixture.cpp, run first by CTest) wrote the reports here.
const fs::path kFixture = FLIP_REPORT_FIXTURE_DIR;
const fs::path kRunReport = kFixture / "run_report";
const fs::path kSweepReport = kFixture / "sweep_report";

class ReportBrowserTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kFixture / "ready"))
        << kFixture << " is not complete: run the fixture (ctest -R ReportBrowserFixture)";
    auto b = Browser::launch({});
    ASSERT_TRUE(b) << b.error().message;
    browser_ = std::make_unique<Browser>(std::move(*b));
  }

  // Opens a page and waits for it to say it is drawn.
  void open(const fs::path& page) {
    const Status s = openReportPage(*browser_, page, 60.0);
    ASSERT_TRUE(s) << s.error().message << consoleText();
  }

  nlohmann::json eval(const std::string& expression) {
    auto v = browser_->evaluate(expression);
    EXPECT_TRUE(v) << v.error().message;
    return v ? *v : nlohmann::json();
  }

  std::string consoleText() const {
    std::string text;
    for (const ConsoleMessage& m : browser_->console()) text += "\n  " + m.level + ": " + m.text;
    return text;
  }

  void expectCleanConsoleAndLocalRequestsOnly() {
    for (const ConsoleMessage& m : browser_->console()) {
      EXPECT_TRUE(m.level != "error" && m.level != "warning" && m.level != "exception")
          << m.level << ": " << m.text;
    }
    EXPECT_FALSE(browser_->requests().empty());
    for (const std::string& url : browser_->requests()) {
      EXPECT_TRUE(url.rfind("file://", 0) == 0 || url.rfind("data:", 0) == 0 ||
                  url.rfind("blob:", 0) == 0)
          << "a request that leaves the report: " << url;
    }
  }

  // Distinct colours of a PNG, counted by the browser itself (its decoder, a 2D canvas).
  int distinctColours(const std::string& png) {
    const std::string b64 = nlohmann::json(encodeBase64(png)).dump();
    const nlohmann::json n = eval(
        "(async () => { const img = new Image(); img.src = 'data:image/png;base64,' + " + b64 +
        "; await img.decode(); const c = document.createElement('canvas'); c.width = img.width;"
        " c.height = img.height; const g = c.getContext('2d'); g.drawImage(img, 0, 0);"
        " const d = g.getImageData(0, 0, c.width, c.height).data; const seen = new Set();"
        " for (let i = 0; i < d.length; i += 4) seen.add((d[i] << 16) | (d[i+1] << 8) | d[i+2]);"
        " return seen.size; })()");
    return n.is_number() ? n.get<int>() : 0;
  }

  std::unique_ptr<Browser> browser_;
};

TEST_F(ReportBrowserTest, TheRunReportOfASmoke20FlightLoadsCleanFromDiskWithNoRequestOutside) {
  open(kRunReport / "index.html");
  expectCleanConsoleAndLocalRequestsOnly();
  const std::string text = eval("document.body.innerText").get<std::string>();
  EXPECT_NE(text.find("smoke20"), std::string::npos);
  EXPECT_NE(text.find("20 / 20"), std::string::npos) << "agents at the goal";
  const nlohmann::json figures = eval("window.flipReport.figures");
  for (const char* id : {"e_dist", "laplacian", "distances", "planning", "network", "replay"}) {
    EXPECT_NE(std::find(figures.begin(), figures.end(), id), figures.end()) << id;
  }
  // Every agent has a row in the per-agent table.
  EXPECT_GE(eval("document.querySelectorAll('table tr').length").get<int>(), 21);
}

TEST_F(ReportBrowserTest, TheReplayAdvancesWhenPlayedAndTheSliderMovesIt) {
  open(kRunReport / "index.html");
  ASSERT_TRUE(eval("!!window.flipReplay && window.flipReplay.frames > 100").get<bool>());
  EXPECT_NEAR(eval("flipReplay.time").get<double>(), 0.0, 0.2);
  const std::string before = eval("document.querySelector('#replay-time').textContent");
  eval("flipReplay.setSpeed(4), document.querySelector('#replay-play').click()");
  ASSERT_TRUE(browser_->waitFor("flipReplay.time > 2", 20.0)) << "the replay does not advance";
  EXPECT_TRUE(eval("flipReplay.playing").get<bool>());
  eval("document.querySelector('#replay-play').click()");  // pause
  EXPECT_FALSE(eval("flipReplay.playing").get<bool>());
  const double paused = eval("flipReplay.time").get<double>();
  eval("new Promise(r => setTimeout(r, 300))");
  EXPECT_EQ(eval("flipReplay.time").get<double>(), paused) << "paused means still";
  const std::string after = eval("document.querySelector('#replay-time').textContent");
  EXPECT_NE(after, before);
  EXPECT_EQ(after.rfind("t = ", 0), 0u) << after;
  // The slider: an input event at its end puts the replay at the last frame.
  eval(
      "(() => { const s = document.querySelector('#replay-slider'); s.value = s.max;"
      " s.dispatchEvent(new Event('input')); })()");
  const double end = eval("flipReplay.time").get<double>();
  EXPECT_GT(end, 20.0);  // smoke20 flies about 28 s
  expectCleanConsoleAndLocalRequestsOnly();
}

TEST_F(ReportBrowserTest, ScreenshotsOfThePageAndOfTheReplayAreNotBlank) {
  open(kRunReport / "index.html");
  const auto page = browser_->screenshot();
  ASSERT_TRUE(page) << page.error().message;
  EXPECT_GT(distinctColours(*page), 50);
  const auto rect = figureClip(*browser_, "replay");
  ASSERT_TRUE(rect) << rect.error().message;
  ASSERT_GT((*rect)["width"].get<double>(), 100.0);
  const auto replay = browser_->screenshot(*rect);
  ASSERT_TRUE(replay) << replay.error().message;
  EXPECT_GT(distinctColours(*replay), 20) << "the 3D scene was not drawn";
}

TEST_F(ReportBrowserTest, PngFiguresAreWrittenForEveryPlotAtPrintResolution) {
  const fs::path figures = kRunReport / "figures";
  for (const char* id : {"e_dist", "distances", "planning", "network", "replay"}) {
    const fs::path file = figures / figureFileName("smoke20-", id);
    const std::string png = flip_test::slurp(file);
    const auto size = pngSize(png);
    ASSERT_TRUE(size.has_value()) << file;
    EXPECT_GE(size->first, 800) << file;  // device scale 2
    EXPECT_GT(distinctColours(png), 10) << file;
  }
}

TEST_F(ReportBrowserTest, TheSweepPageListsEveryCellAndLinksEveryRunPage) {
  open(kSweepReport / "index.html");
  expectCleanConsoleAndLocalRequestsOnly();
  EXPECT_EQ(eval("document.querySelectorAll('#sweep-table tr[data-cell]').length").get<int>(), 4);
  const nlohmann::json links =
      eval("[...document.querySelectorAll('#sweep-table a')].map(a => a.getAttribute('href'))");
  // Only the runs with a directory to report have a page: agents.count 1 (2 cells x 2 seeds); the
  // stand-in's count-5 runs left no summary.
  ASSERT_EQ(links.size(), 4u);
  for (const auto& href : links) {
    EXPECT_TRUE(fs::exists(kSweepReport / href.get<std::string>())) << href;
  }
  const nlohmann::json figures = eval("window.flipReport.figures");
  EXPECT_NE(std::find(figures.begin(), figures.end(), "heatmap-goal_fraction"), figures.end());
  // A run page from a summary alone (no metrics, no positions) still loads cleanly.
  open(kSweepReport / links[0].get<std::string>());
  expectCleanConsoleAndLocalRequestsOnly();
  open(kSweepReport / links[2].get<std::string>());
  expectCleanConsoleAndLocalRequestsOnly();
}

// Chromium's processes: its group, and its crash handlers (they leave the group; their command
// line names the browser's profile).
std::vector<pid_t> chromiumProcesses(pid_t group, const std::string& profile) {
  std::vector<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = std::stoi(name);
    const std::string cmdline = flip_test::slurp(entry.path() / "cmdline");
    if (getpgid(pid) == group || cmdline.find(profile) != std::string::npos) out.push_back(pid);
  }
  return out;
}

TEST_F(ReportBrowserTest, ClosingTheBrowserLeavesNoProcessOfIt) {
  const pid_t pid = browser_->pid();
  ASSERT_GT(pid, 0);
  const std::string profile = browser_->profile().string() + "/";
  EXPECT_GE(chromiumProcesses(pid, profile).size(), 4u);  // browser, renderer, GPU, crash handler
  browser_.reset();
  std::string left;
  for (pid_t p : chromiumProcesses(pid, profile)) {
    left +=
        " " + std::to_string(p) + ":" + flip_test::slurp("/proc/" + std::to_string(p) + "/stat");
  }
  EXPECT_TRUE(left.empty()) << "processes of the browser are left:" << left;
}

}  // namespace
}  // namespace flip::report
