// flip_launch: `run` and `check` for scenario files (docs/processes.md, docs/scenario_format.md).
#include "flip/launch/launcher.hpp"

#include <iostream>

int main(int argc, char** argv) {
  const auto options = flip::launch::parseCommandLine({argv + 1, argv + argc});
  if (!options) {
    std::cerr << options.error().message << "\n\n" << flip::launch::usage();
    return 2;
  }
  return flip::launch::runLauncher(*options, std::cout, std::cerr);
}
