// flip_sweep: `./flip sweep SWEEP.yaml` (docs/experiments.md).
#include <csignal>
#include <iostream>
#include <variant>

#include "flip/sweep/sweep_command.hpp"

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);  // as flip_launch: a closed stdout must not kill the sweep
  const auto parsed = flip::sweep::parseSweepCommandLine({argv + 1, argv + argc});
  if (const auto status = flip::cli::exitStatusFor(parsed)) return *status;
  return flip::sweep::runSweepCommand(std::get<flip::sweep::SweepOptions>(*parsed), std::cout,
                                      std::cerr);
}
