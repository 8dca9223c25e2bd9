// flip_agent: one FLIP agent process (docs/processes.md for the arguments, docs/runtime.md for
// what it does). Parses the arguments, constructs the node, runs it until SIGINT or SIGTERM.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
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
  flip::agent::AgentOptions options = std::get<flip::agent::AgentOptions>(*parsed);
  if (const char* cache = std::getenv("FLIP_ESDF_CACHE"); cache != nullptr) {
    const std::string value = cache;
    if (value != "0" && value != "1") {
      std::fprintf(stderr, "flip_agent: FLIP_ESDF_CACHE: expected 0 or 1, got '%s'\n", cache);
      return 2;
    }
    options.esdf_cache = value == "1";
  }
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
