// flip_sweep's command line (CLI11).
#include "flip/common/cli_app.hpp"
#include "flip/sweep/sweep_command.hpp"

namespace flip::sweep {

Result<cli::Parsed<SweepOptions>> parseSweepCommandLine(const std::vector<std::string>& args) {
  SweepOptions o;
  CLI::App app{
      "Flies every cell of a sweep file (a grid of scenario overrides times seeds) as ordinary "
      "flip_launch flights and writes results.csv and results.md (docs/experiments.md).\n"
      "Exit: 0 every run ok, 1 some run failed or timed out, 2 invalid sweep file or usage, "
      "128+signal when interrupted.",
      "flip_sweep"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("sweep", o.sweep_file, "the sweep file")->required();
  app.add_option("--out", o.out, "sweep directory (default sweeps/<name>-<YYYYmmdd-HHMMSS>)");
  app.add_flag("--resume", o.resume,
               "continue the sweep in --out: fly the runs that have no record yet");
  app.add_flag("--retry-failed", o.retry_failed,
               "with --resume: also fly again the runs recorded as failed or timed out");
  app.add_flag("--check", o.check, "validate the sweep file and every run's scenario only");
  app.add_option("--only", o.only,
                 "fly only the runs whose id matches this regular expression (e.g. '^000-.*-s1$'); "
                 "the others stay without a record");
  app.add_option("--jobs", o.jobs, "flights side by side (default: the file's jobs, else 1)")
      ->check(CLI::Range(1, 64));
  app.add_option("--timeout", o.timeout_s, "wall-clock limit per flight in seconds")
      ->check(CLI::PositiveNumber);
  app.add_option("--launch-bin", o.launch_bin, "flip_launch to use (default: beside flip_sweep)");
  app.add_option("--root", o.project_root,
                 "project root: relative bases are looked up here "
                 "after the sweep file's directory");
  auto parsed = cli::parseInto(app, args, o);
  if (!parsed) return parsed.error();
  if (auto* options = std::get_if<SweepOptions>(&*parsed)) {
    if (options->resume && !options->out) {
      return Error{"flip_sweep: --resume needs --out, the sweep directory to continue"};
    }
    if (options->retry_failed && !options->resume) {
      return Error{"flip_sweep: --retry-failed goes with --resume"};
    }
    options->command_line = "flip_sweep";
    for (const std::string& a : args) options->command_line += " " + a;
  }
  return parsed;
}

}  // namespace flip::sweep
