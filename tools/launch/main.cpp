// flip_launch: `run` and `check` for scenario files (docs/processes.md, docs/scenario_format.md).
#include <iostream>
#include <variant>

#include "flip/launch/launcher.hpp"

int main(int argc, char** argv) {
  const auto parsed = flip::launch::parseCommandLine({argv + 1, argv + argc});
  if (!parsed) {
    std::cerr << parsed.error().message << "\n";
    return 2;
  }
  if (const auto* help = std::get_if<flip::cli::HelpRequested>(&*parsed)) {
    std::cout << help->text;
    return 0;
  }
  return flip::launch::runLauncher(std::get<flip::launch::LaunchOptions>(*parsed), std::cout,
                                   std::cerr);
}
