// flip_world: the world process of a FLIP run (docs/runtime.md, docs/processes.md). Parses the
// arguments, loads the scenario and the map, blocks the stop signals into a signalfd, runs.
#include "flip/sim_world/world_node.hpp"

#include "flip/scenario/loader.hpp"
#include "flip/sim_world/options.hpp"
#include "flip/sim_world/world_map.hpp"

#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  namespace cli = flip::cli;
  namespace sim_world = flip::sim_world;
  namespace transport = flip::transport;
  using flip::Result;
  const std::vector<std::string> args(argv + 1, argv + argc);
  const auto parsed = sim_world::parseWorldOptions(args);
  if (const auto status = cli::exitStatusFor(parsed)) return *status;
  const auto* options = std::get_if<sim_world::WorldOptions>(&*parsed);
  Result<transport::TransportOverrides> dds = transport::overridesFromEnvironment();
  if (!dds) {
    std::fprintf(stderr, "flip_world: %s\n", dds.error().message.c_str());
    return 2;
  }
  // Blocked before any DDS thread exists, so every thread inherits the mask and the signals
  // reach only the signalfd.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  sigaddset(&stop, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  const int signal_fd = signalfd(-1, &stop, SFD_CLOEXEC);
  if (signal_fd < 0) {
    std::perror("flip_world: signalfd");
    return 1;
  }
  Result<flip::scenario::Scenario> scenario = flip::scenario::loadScenario(options->scenario);
  if (!scenario) {
    std::fprintf(stderr, "flip_world: %s\n", scenario.error().message.c_str());
    return 2;
  }
  Result<sim_world::WorldMap> map = sim_world::buildWorldMap(*scenario);
  if (!map) {
    std::fprintf(stderr, "flip_world: %s\n", map.error().message.c_str());
    return 1;
  }
  auto node = sim_world::WorldNode::create(*options, *scenario, std::move(*map), signal_fd, *dds);
  if (!node) {
    std::fprintf(stderr, "flip_world: %s\n", node.error().message.c_str());
    return 1;
  }
  const int status = (*node)->run();
  node->reset();
  close(signal_fd);
  return status;
}
