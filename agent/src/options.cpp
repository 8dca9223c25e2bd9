// flip_agent's options as a CLI11 app.
#include "flip/agent/options.hpp"

#include "flip/common/cli_app.hpp"

namespace flip::agent {

Result<cli::Parsed<AgentOptions>> parseAgentOptions(const std::vector<std::string>& args) {
  AgentOptions o;
  CLI::App app{
      "One FLIP agent: plans its trajectory among the others' and flies it.\n"
      "Started by flip_launch (docs/processes.md, docs/runtime.md).",
      "flip_agent"};
  app.add_option("--scenario", o.scenario, "the run's scenario.yaml")->required();
  app.add_option("--agent-id", o.agent_id, "this agent's id, below agents.count")
      ->required()
      ->check(CLI::Range(0u, 100000u));
  app.add_option("--index", o.index, "this participant's index in the run (= the agent id)")
      ->check(CLI::Range(0u, 100000u));
  app.add_option("--domain", o.domain, "the run's DDS domain id")->check(CLI::Range(0u, 232u));
  app.add_option("--run-dir", o.run_dir, "the run directory");
  return cli::parseInto(app, args, o);
}

}  // namespace flip::agent
