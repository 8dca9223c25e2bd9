// flip_world's options as a CLI11 app.
#include "flip/sim_world/options.hpp"

#include "flip/common/cli_app.hpp"

namespace flip::sim_world {

Result<cli::Parsed<WorldOptions>> parseWorldOptions(const std::vector<std::string>& args) {
  WorldOptions o;
  CLI::App app{
      "The FLIP world process: sim clock, obstacle map, ground truth, collisions, faults.\n"
      "Started by flip_launch (docs/processes.md, docs/runtime.md).",
      "flip_world"};
  app.add_option("--scenario", o.scenario, "the run's scenario.yaml")->required();
  app.add_option("--domain", o.domain, "the run's DDS domain id")
      ->required()
      ->check(CLI::Range(0u, 232u));
  app.add_option("--index", o.index, "this participant's index in the run (agents.count)")
      ->required()
      ->check(CLI::Range(0u, 100000u));
  app.add_option("--run-dir", o.run_dir, "the run directory (ready.json goes there)")->required();
  return cli::parseInto(app, args, o);
}

}  // namespace flip::sim_world
