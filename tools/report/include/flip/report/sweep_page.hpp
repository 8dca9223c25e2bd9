// A sweep directory (docs/experiments.md) as the data of its report page (window.FLIP_REPORT,
// kind "sweep"; docs/report.md): the swept axes (the settings whose values differ between cells,
// and the base when there are several), per cell the mean and standard deviation over its ok runs
// of each summary measure, and every run with its status and its page.
#pragma once

#include "flip/common/result.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace flip::report {

// True when `dir` holds a sweep's plan.json.
bool isSweepDir(const std::filesystem::path& dir);

struct SweepRunEntry {
  std::string id;
  std::filesystem::path dir;  // runs/<id>; may not exist (not flown)
  bool has_run_dir = false;   // a run directory with a summary or metrics to report
};

struct SweepPage {
  std::string title;
  nlohmann::json data;
  std::vector<SweepRunEntry> runs;  // in plan order
  std::vector<std::string> warnings;
};

struct SweepPageOptions {
  std::string up_href;
  std::string generated_utc;
  // The page of a run, relative to the sweep's page; empty: no link.
  std::function<std::string(const std::string& run_id)> run_href;
};

// The measures plotted and tabled, in order: key (a summary.json key, or goal_fraction,
// collisions and wall_s, which the report derives), label, and a short label with the unit for a
// plot's value axis.
struct SweepMeasure {
  const char* key;
  const char* label;
  const char* short_label;
};
const std::vector<SweepMeasure>& sweepMeasures();

// The measure's value for one run (NaN when the summary lacks it).
double measureValue(const std::string& key, const nlohmann::json& summary, double wall_s);

Result<SweepPage> buildSweepPage(const std::filesystem::path& sweep_dir,
                                 const SweepPageOptions& options);

}  // namespace flip::report
