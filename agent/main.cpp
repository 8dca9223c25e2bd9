// flip_agent: one FLIP agent process (docs/processes.md for the arguments, docs/runtime.md for
// what it does). Parses the arguments, constructs the node, runs it until SIGINT or SIGTERM.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "flip/agent/agent_node.hpp"
#include "flip/agent/options.hpp"
#include "flip/transport/overrides.hpp"

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int /*signal*/) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  const auto parsed = flip::agent::parseAgentOptions({argv + 1, argv + argc});
  if (const auto status = flip::cli::exitStatusFor(parsed)) return *status;
  const auto& options = std::get<flip::agent::AgentOptions>(*parsed);
  const auto dds = flip::transport::overridesFromEnvironment();
  if (!dds) {
    std::fprintf(stderr, "flip_agent: %s\n", dds.error().message.c_str());
    return 2;
  }

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  auto node = flip::agent::AgentNode::create(options, *dds);
  if (!node) {
    std::fprintf(stderr, "flip_agent %u: %s\n", options.agent_id, node.error().message.c_str());
    return 1;
  }
  return (*node)->run(g_stop);
}
