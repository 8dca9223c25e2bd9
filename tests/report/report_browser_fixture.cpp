// The report browser tests' fixture (a CTest FIXTURES_SETUP step, so the flight is made once for
// all of them): flies smoke20 with the real launcher, reports it with --png, makes a 2 x 2 x 2
// sweep through the real flip_sweep with the sweep tests' stand-in launcher and reports it.
// Usage: report_browser_fixture DIR. Writes DIR/ready last; exit 0 when everything worked.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "flip_test/child_process.hpp"

namespace fs = std::filesystem;
using flip::testing::ChildProcess;

namespace {

bool runTool(const std::vector<std::string>& argv, const fs::path& log, int timeout_s,
             bool failures_allowed = false) {
  std::printf("fixture: %s\n", argv[0].c_str());
  std::fflush(stdout);
  ChildProcess p(argv, log, std::chrono::seconds(30));
  const auto status = p.waitExit(std::chrono::seconds(timeout_s));
  const bool ok = status && (status->success() || (failures_allowed && status->code == 1));
  if (!ok) {
    std::fprintf(stderr, "fixture: %s %s; its output is in %s\n", argv[0].c_str(),
                 status ? status->describe().c_str() : "did not finish", log.c_str());
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: report_browser_fixture DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path run = dir / "smoke20";
  if (!runTool({FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/smoke20.yaml", "--out",
                run.string(), "--quiet"},
               dir / "launch.log", 300)) {
    return 1;
  }
  if (!runTool({FLIP_REPORT_BIN, run.string(), "--out", (dir / "run_report").string(), "--png"},
               dir / "report_run.log", 180)) {
    return 1;
  }
  // agents.count 1: the stand-in completes with a summary; 5: it exits 0 without one.
  std::ofstream(dir / "base.yaml")
      << "name: base\nagents: {count: 1, start_center: [0, 0, 20], goal_center: [30, 0, 20]}\n"
         "duration_s: 5\n";
  std::ofstream(dir / "grid.yaml") << "name: grid\nbase: base.yaml\naxes:\n  agents.count: [1, 5]\n"
                                      "  network.default.loss: [0, 0.3]\nseeds: [1, 2]\n";
  if (!runTool({FLIP_SWEEP_BIN, (dir / "grid.yaml").string(), "--out", (dir / "sweep").string(),
                "--launch-bin", FLIP_FAKE_LAUNCH_BIN},
               dir / "sweep.log", 180, true)) {
    return 1;
  }
  if (!runTool(
          {FLIP_REPORT_BIN, (dir / "sweep").string(), "--out", (dir / "sweep_report").string()},
          dir / "report_sweep.log", 180)) {
    return 1;
  }
  std::ofstream(dir / "ready") << "ok\n";
  return 0;
}
