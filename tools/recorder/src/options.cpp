// flip_recorder's options as a CLI11 app.
#include "flip/recorder/options.hpp"

#include "flip/common/cli_app.hpp"

namespace flip::recorder {

Result<cli::Parsed<Options>> parseOptions(const std::vector<std::string>& args) {
  Options o;
  bool no_positions = false;
  CLI::App app{
      "The FLIP recorder: writes a run's time series, events and summary.json.\n"
      "Started by flip_launch (docs/processes.md, tools/recorder/README.md).",
      "flip_recorder"};
  cli::addRunArguments(app, o.scenario, o.domain, o.index, o.run_dir, "agents.count + 1");
  app.add_flag("--no-positions", no_positions, "leave out the positions.csv rows");
  app.add_flag("--resume", o.resume,
               "a restart: append to the run directory's files and take up their statistics");
  auto parsed = cli::parse(app, args);
  if (!parsed) {
    return parsed.error();
  }
  if (*parsed) {
    return cli::Parsed<Options>(**parsed);
  }
  o.positions = !no_positions;
  return cli::Parsed<Options>(o);
}

}  // namespace flip::recorder
