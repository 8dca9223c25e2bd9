// Running a CLI11 app over a process's arguments; include it only where the options are declared
// (CLI11 is a large header). Errors name the program and the option:
// "flip_world: --domain: Value 300 not in range 0 to 232 (flip_world --help lists the options)".
#pragma once

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "flip/common/command_line.hpp"
#include "flip/common/result.hpp"

namespace flip::cli {

// Parses `args` (without the program name) into the options bound to `app`: nothing on success,
// the help text when asked for it, an Error on a usage mistake.
inline Result<std::optional<HelpRequested>> parse(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  try {
    app.parse(args);
  } catch (const CLI::CallForHelp&) {
    return std::optional<HelpRequested>(HelpRequested{app.help()});
  } catch (const CLI::ParseError& e) {
    return Error{app.get_name() + ": " + e.what() + " (" + app.get_name() +
                 " --help lists the options)"};
  }
  return std::optional<HelpRequested>{};
}

// The arguments flip_launch gives every process of a run (docs/processes.md section 2), each
// required: --scenario, --domain, --index (described by `index_meaning`) and --run-dir.
template <typename Path>
void addRunArguments(CLI::App& app, Path& scenario, uint32_t& domain, uint32_t& index,
                     Path& run_dir, const std::string& index_meaning) {
  app.add_option("--scenario", scenario, "the run's scenario.yaml")->required();
  app.add_option("--domain", domain, "the run's DDS domain id")
      ->required()
      ->check(CLI::Range(0u, 232u));
  app.add_option("--index", index, "this participant's index in the run (" + index_meaning + ")")
      ->required()
      ->check(CLI::Range(0u, 100000u));
  app.add_option("--run-dir", run_dir, "the run directory")->required();
}

// parse() into `options`: the options, the help text, or the error.
template <typename Options>
Result<Parsed<Options>> parseInto(CLI::App& app, const std::vector<std::string>& args,
                                  const Options& options) {
  auto parsed = parse(app, args);
  if (!parsed) {
    return parsed.error();
  }
  if (*parsed) {
    return Parsed<Options>(**parsed);
  }
  return Parsed<Options>(options);
}

}  // namespace flip::cli
