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
  cli::addRunArguments(app, o.scenario, o.domain, o.index, o.run_dir, "= the agent id");
  app.add_option("--agent-id", o.agent_id, "this agent's id, below agents.count")
      ->required()
      ->check(CLI::Range(0u, 100000u));
  app.add_flag("--rejoin", o.rejoin,
               "a restarted process: start from this agent's position in the ground truth");
  return cli::parseInto(app, args, o);
}

}  // namespace flip::agent
