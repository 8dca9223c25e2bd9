// flip_launch's command line as a CLI11 app with the subcommands run and check.
#include "flip/launch/options.hpp"

#include "flip/common/cli_app.hpp"

#include <sstream>

namespace flip::launch {
namespace {

constexpr const char* kDescription =
    "Flies FLIP scenarios: one process per agent, the world and the recorder.\n"
    "Exit: 0 ok, 1 a process crashed or failed to start, 2 invalid scenario or usage,\n"
    "3 timed out, 128+signal when interrupted (docs/processes.md).";

// The options `run` and `check` share: the scenario and what changes it.
// An option given twice takes its last value (scripts append overrides), except --set, which
// collects them all.
void addScenarioOptions(CLI::App& command, LaunchOptions& o) {
  command.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  command.add_option("scenario", o.scenario, "the scenario file (docs/scenario_format.md)")
      ->required();
  command
      .add_option("--set", o.sets,
                  "key=value: override a scenario field by dotted path (agents.count=40, "
                  "network.default.loss=0.2, faults[0].at_s=5); repeatable")
      ->allow_extra_args(false)
      ->take_all();
  command.add_option("--agents", o.agents, "same as --set agents.count=N")
      ->check(CLI::Range(1, 1000));
  command.add_flag("--secure", o.secure,
                   "same as --set security=true: DDS-Security (authentication, per-role topic "
                   "permissions, encryption) with keys made for the run in <run>/security");
}

}  // namespace

Result<cli::Parsed<LaunchOptions>> parseCommandLine(const std::vector<std::string>& args) {
  LaunchOptions o;
  CLI::App app{kDescription, "flip_launch"};
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand(
      "run",
      "validate SCENARIO, start flip_world, flip_recorder and N flip_agent processes in "
      "one process group, show progress, enforce the wall timeout, tear everything down "
      "and print the summary");
  CLI::App* check =
      app.add_subcommand("check", "validate SCENARIO only and list every problem (exit 2)");
  CLI::App* help = app.add_subcommand("help", "this text");
  addScenarioOptions(*run, o);
  addScenarioOptions(*check, o);
  run->add_option("--out", o.out, "run directory (default runs/<name>-<YYYYmmdd-HHMMSS>)");
  run->add_option("--timeout", o.timeout_s,
                  "wall-clock limit in seconds (default: the scenario's timeout_s)")
      ->check(CLI::PositiveNumber);
  run->add_option("--grace", o.grace_s, "seconds between SIGTERM and SIGKILL at teardown")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  run->add_option("--domain", o.domain, "DDS domain id (default: the first free one, locked)")
      ->check(CLI::Range(0, 115));
  run->add_option("--lock-dir", o.lock_dir, "where domain locks live")->capture_default_str();
  run->add_option("--world-bin", o.world_bin, "flip_world to start (default: the build tree's)");
  run->add_option("--recorder-bin", o.recorder_bin, "flip_recorder to start");
  run->add_option("--agent-bin", o.agent_bin, "flip_agent to start");
  run->add_flag("--quiet", o.quiet, "no progress line");
  std::string part;
  run->add_option("--part", part,
                  "K/P: start part K of a run across P hosts (its block of agents; the world "
                  "and the recorder with part 1); needs --peers and --domain");
  run->add_option("--peers", o.peers, "A1,...,AP: each part's host address (IPv4), in part order")
      ->delimiter(',');
  run->add_option("--hosts", o.hosts_file,
                  "FILE: start every part of a run across hosts as FILE says (ssh), stop them "
                  "all on Ctrl-C or a failure, and merge their run directories here");
  run->add_flag("--stop-on-eof", o.stop_on_eof,
                "stop the run, as on SIGHUP, when standard input ends");
  run->add_option("--agent-nice", o.agent_nice,
                  "N: the agents run N nice levels below the world and the recorder (0..19): the "
                  "world then keeps the asked clock rate even when the agents cannot keep up")
      ->check(CLI::Range(0, 19))
      ->capture_default_str();

  if (!args.empty() && args[0].rfind('-', 0) != 0 && args[0] != "run" && args[0] != "check" &&
      args[0] != "help") {
    return Error{"flip_launch: unknown command '" + args[0] + "' (expected run, check or help)"};
  }
  const std::vector<std::string> asked = args.empty() ? std::vector<std::string>{"--help"} : args;
  auto parsed = cli::parse(app, asked);
  if (!parsed) {
    return parsed.error();
  }
  if (*parsed || help->parsed()) {
    return cli::Parsed<LaunchOptions>(cli::HelpRequested{app.help()});
  }
  o.command = check->parsed() ? Command::kCheck : Command::kRun;
  if (!part.empty()) {
    int k = 0;
    int p = 0;
    char slash = 0;
    std::istringstream in(part);
    if (!(in >> k >> slash >> p) || slash != '/' || !in.eof() || p < 1 || k < 1 || k > p) {
      return Error{"flip_launch: --part: expected K/P with 1 <= K <= P (e.g. 2/3), got '" + part +
                   "'"};
    }
    o.part = std::pair{k, p};
  }
  if (o.part && o.peers.size() != static_cast<std::size_t>(o.part->second)) {
    return Error{"flip_launch: --peers: --part " + part + " needs " +
                 std::to_string(o.part->second) + " addresses, one per part, got " +
                 std::to_string(o.peers.size())};
  }
  if (!o.part && !o.peers.empty()) {
    return Error{"flip_launch: --peers: only with --part K/P"};
  }
  if (o.part && !o.domain) {
    return Error{"flip_launch: --part: needs --domain D (every part of the run uses the same)"};
  }
  if (o.hosts_file && o.part) {
    return Error{"flip_launch: --hosts: starts every part itself; not with --part"};
  }
  return cli::Parsed<LaunchOptions>(o);
}

}  // namespace flip::launch
