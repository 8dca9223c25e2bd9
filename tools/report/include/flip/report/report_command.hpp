// flip_report: `./flip report RUN_OR_SWEEP_DIR... [--out DIR] [--png]` (docs/report.md).
// Exit: 0 written, 1 a page or figure could not be written, 2 usage or an input that is neither a
// run nor a sweep directory (every such problem listed).
#pragma once

#include "flip/common/command_line.hpp"
#include "flip/common/result.hpp"

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace flip::report {

struct ReportOptions {
  std::vector<std::filesystem::path> inputs;
  std::optional<std::filesystem::path> out;  // default: INPUT/report for one input
  bool png = false;
  bool replay = true;
  std::filesystem::path assets;  // the staged assets (default: the build's)
  std::string chromium = "chromium";
  double timeout_s = 120.0;  // per page in the browser
};

Result<cli::Parsed<ReportOptions>> parseReportCommandLine(const std::vector<std::string>& args);

int runReportCommand(const ReportOptions& options, std::ostream& out, std::ostream& err);

}  // namespace flip::report
