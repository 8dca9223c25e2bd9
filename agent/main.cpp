// flip_agent: one FLIP agent process (docs/processes.md for the arguments, docs/runtime.md for
// what it does). Parses the arguments, constructs the node, runs it until SIGINT or SIGTERM.
#include "flip/agent/agent_node.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int /*signal*/) { g_stop.store(true); }

int usage(const char* why) {
  std::fprintf(stderr,
               "flip_agent: %s\nusage: flip_agent --scenario FILE --domain D --index K --run-dir DIR --agent-id I\n",
               why);
  return 2;
}

bool parseUint(const char* text, uint32_t& out) {
  char* end = nullptr;
  const unsigned long v = std::strtoul(text, &end, 10);
  if (end == text || *end != '\0' || v > 0xFFFFFFFFul) return false;
  out = static_cast<uint32_t>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  flip::agent::AgentOptions opt;
  bool have_id = false, have_scenario = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage(("missing value for " + arg).c_str());
    const char* value = argv[++i];
    if (arg == "--scenario") {
      opt.scenario = value;
      have_scenario = true;
    } else if (arg == "--run-dir") {
      opt.run_dir = value;
    } else if (arg == "--domain") {
      if (!parseUint(value, opt.domain)) return usage("--domain: expected a number");
    } else if (arg == "--index") {
      if (!parseUint(value, opt.index)) return usage("--index: expected a number");
    } else if (arg == "--agent-id") {
      if (!parseUint(value, opt.agent_id)) return usage("--agent-id: expected a number");
      have_id = true;
    } else {
      return usage(("unknown argument " + arg).c_str());
    }
  }
  if (!have_scenario || !have_id) return usage("--scenario and --agent-id are required");

  auto dds = flip::transport::overridesFromEnvironment();
  if (!dds) {
    std::fprintf(stderr, "flip_agent: %s\n", dds.error().message.c_str());
    return 2;
  }
  opt.dds = *dds;

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  auto node = flip::agent::AgentNode::create(opt);
  if (!node) {
    std::fprintf(stderr, "flip_agent %u: %s\n", opt.agent_id, node.error().message.c_str());
    return 1;
  }
  return (*node)->run(g_stop);
}
