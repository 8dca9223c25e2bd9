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
  cli::addRunArguments(app, o.scenario, o.domain, o.index, o.run_dir, "agents.count");
  app.add_flag("--resume", o.resume,
               "a restart: take up the run directory's world_state.json and fly on");
  return cli::parseInto(app, args, o);
}

}  // namespace flip::sim_world
