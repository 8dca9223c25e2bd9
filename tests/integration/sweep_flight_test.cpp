// The cheapest cell of each shipped experiment (scenarios/experiments/, docs/results.md), flown by
// the real `./flip sweep` as real multi-process flights: what a user checks in results.csv after
// a sweep — the run is recorded ok, every agent reached its goal, nothing collided, the formation
// held, and the run directory is complete. The full sweeps are documented runs, not tests.
#include <gtest/gtest.h>

#include "flip_test/child_process.hpp"
#include "flip_test/temp_dir.hpp"
#include "flip_test/text_file.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using flip::testing::ChildProcess;
using flip_test::slurp;
using namespace std::chrono_literals;

// results.csv as one map per row, header names as keys (RFC 4180 quoting).
std::vector<std::map<std::string, std::string>> readCsv(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          field += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        fields.push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    fields.push_back(field);
    return fields;
  };
  std::string line;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

struct Cell {
  const char* sweep;  // scenarios/experiments/<sweep>.yaml
  const char* only;   // the run's id
  double e_dist_bound;
};

class SweepFlightTest : public ::testing::TestWithParam<Cell> {};

TEST_P(SweepFlightTest, TheCheapestCellFliesCleanThroughTheSweep) {
  const Cell cell = GetParam();
  flip_test::TempDir tmp("sweep_flight");
  const fs::path out = tmp.path() / "sweep";
  const fs::path log = tmp.path() / "sweep.log";
  ChildProcess sweep(
      {FLIP_SWEEP_BIN, std::string(FLIP_SCENARIO_DIR) + "/experiments/" + cell.sweep + ".yaml",
       "--out", out.string(), "--only", std::string("^") + cell.only + "$", "--jobs", "1"},
      log, 40s);
  const auto status = sweep.waitExit(480s);
  ASSERT_TRUE(status) << "the sweep did not end; " << slurp(log);
  EXPECT_EQ(status->code, 0) << slurp(log);

  std::map<std::string, std::string> run;
  for (const auto& row : readCsv(out / "results.csv")) {
    if (row.at("id") == cell.only) run = row;
  }
  ASSERT_FALSE(run.empty()) << cell.only << " is not in results.csv";
  EXPECT_EQ(run["status"], "ok") << run["reason"];
  EXPECT_EQ(run["agents_reached_goal"], run["normal_agents"]);
  EXPECT_EQ(run["collisions_obstacle"], "0");
  EXPECT_EQ(run["collisions_agent"], "0");
  EXPECT_EQ(run["processes_crashed"], "0");
  ASSERT_FALSE(run["e_dist_normal_mean"].empty());
  EXPECT_LT(std::stod(run["e_dist_normal_mean"]), cell.e_dist_bound);
  const fs::path dir = out / "runs" / cell.only;
  for (const char* f : {"scenario.yaml", "summary.json", "processes.json", "metrics.csv",
                        "positions.csv", "planning.csv", "events.jsonl"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_NE(slurp(out / "results.md").find("1 of "), std::string::npos);
}

// The bounds are docs/results.md's measurements with room for a loaded machine; the network cell
// gets the paper's bar for a degraded swarm.
INSTANTIATE_TEST_SUITE_P(
    Experiments, SweepFlightTest,
    ::testing::Values(Cell{"loss_latency20", "015-loss=0.5_latency_ms=500-s1", 0.5},
                      Cell{"shapes20", "000-shape=heart_method=flip-s1", 0.3},
                      Cell{"rectangle", "000-map#0_method=flip-s1", 0.1},
                      Cell{"table1_forest", "001-smoke20_method=laplacian-s1", 0.3},
                      Cell{"network20", "027-default#6_latency_ms=200_method=laplacian-s1", 1.0}),
    [](const ::testing::TestParamInfo<Cell>& info) { return std::string(info.param.sweep); });

}  // namespace
