// flip_report's command line (CLI11).
#include "flip/common/cli_app.hpp"
#include "flip/report/report_command.hpp"

namespace flip::report {

Result<cli::Parsed<ReportOptions>> parseReportCommandLine(const std::vector<std::string>& args) {
  ReportOptions o;
  o.assets = FLIP_REPORT_ASSET_DIR;
  CLI::App app{
      "Writes an HTML report (plots, tables, a 3D replay; opens offline from disk) of run and "
      "sweep directories, and with --png the same plots as PNG figures (docs/report.md).\n"
      "Exit: 0 written, 1 a page or figure failed, 2 usage or a bad input directory.",
      "flip_report"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("dirs", o.inputs, "run directories (runs/<name>-<time>) and sweep directories")
      ->required();
  app.add_option("--out", o.out,
                 "report directory (default: DIR/report for one input; required for several)");
  app.add_flag("--png", o.png, "also write OUT/figures/*.png through headless Chromium");
  app.add_flag(
      "--no-replay", [&o](std::int64_t) { o.replay = false; },
      "leave out the 3D replay (no positions: a much smaller page)");
  app.add_option("--assets", o.assets, "the staged page assets (default: the build's)");
  app.add_option("--chromium", o.chromium, "the browser for --png (default: chromium in PATH)");
  app.add_option("--timeout", o.timeout_s, "seconds a page may take to draw in the browser")
      ->check(CLI::PositiveNumber);
  auto parsed = cli::parseInto(app, args, o);
  if (!parsed) return parsed.error();
  if (auto* options = std::get_if<ReportOptions>(&*parsed)) {
    if (options->inputs.size() > 1 && !options->out) {
      return Error{"flip_report: --out is needed with several directories"};
    }
  }
  return parsed;
}

}  // namespace flip::report
