// flip_report: `./flip report RUN_OR_SWEEP_DIR... [--out DIR] [--png]` (docs/report.md).
#include <csignal>
#include <iostream>
#include <variant>

#include "flip/report/report_command.hpp"

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  const auto parsed = flip::report::parseReportCommandLine({argv + 1, argv + argc});
  if (const auto status = flip::cli::exitStatusFor(parsed)) return *status;
  return flip::report::runReportCommand(std::get<flip::report::ReportOptions>(*parsed), std::cout,
                                        std::cerr);
}
