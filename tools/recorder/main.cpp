// flip_recorder: records a run (docs/runtime.md, Recorder); SIGINT or SIGTERM writes
// summary.json and exits 0. Arguments: docs/processes.md section 2.
#include "flip/recorder/recorder_node.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const auto parsed = flip::recorder::parseOptions(args);
  if (const auto status = flip::cli::exitStatusFor(parsed)) return *status;
  const auto* options = std::get_if<flip::recorder::Options>(&*parsed);
  const auto dds = flip::transport::overridesFromEnvironment();
  if (!dds) {
    std::fprintf(stderr, "flip_recorder: %s\n", dds.error().message.c_str());
    return 2;
  }
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  auto node = flip::recorder::RecorderNode::create(*options, *dds);
  if (!node) {
    std::fprintf(stderr, "flip_recorder: %s\n", node.error().message.c_str());
    return 1;
  }
  return (*node)->run(g_stop).ok() ? 0 : 1;
}
