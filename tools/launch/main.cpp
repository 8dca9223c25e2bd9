// flip_launch: `run` and `check` for scenario files (docs/processes.md, docs/scenario_format.md).
#include <csignal>
#include <iostream>
#include <variant>

#include "flip/launch/launcher.hpp"

int main(int argc, char** argv) {
  // `flip run ... | head` closes stdout early: a write must fail, not kill the launcher before it
  // has torn its run down (its children reset SIGPIPE when they start).
  std::signal(SIGPIPE, SIG_IGN);
  const auto parsed = flip::launch::parseCommandLine({argv + 1, argv + argc});
  if (const auto status = flip::cli::exitStatusFor(parsed)) return *status;
  return flip::launch::runLauncher(std::get<flip::launch::LaunchOptions>(*parsed), std::cout,
                                   std::cerr);
}
