// flip_dds_probe: measures flip_transport with N processes on this machine (see probe.hpp).
#include <cstdio>
#include <exception>
#include <string>

#include "probe.hpp"

namespace {

constexpr const char* kUsage =
    "usage: flip_dds_probe run --procs N [--rate HZ] [--warmup S] [--window S] [--domain D]\n"
    "         [--pieces P] [--profile XML] [--loss P] [--latency-ms MS] [--jitter-ms MS]\n"
    "         [--out-dir DIR] [--label TEXT] [--batch B --batch-gap S]\n"
    "Spawns N processes (own process group) that exchange trajectories through flip_transport\n"
    "and prints one JSON line: time until all matched, CPU, RSS, latency p50/p99, delivery.\n";

}  // namespace

int main(int argc, char** argv) {
  flip::tools::ProbeOptions options;
  std::string role;
  try {
    role = flip::tools::parseProbeOptions(argc, argv, options);
  } catch (const std::exception&) {
    role.clear();
  }
  const auto dds = flip::transport::overridesFromEnvironment();
  if (!dds) {
    std::fprintf(stderr, "flip_dds_probe: %s\n", dds.error().message.c_str());
    return 2;
  }
  options.dds = *dds;
  if (role == "child") {
    return flip::tools::runProbeChild(options);
  }
  if (role == "run") {
    return flip::tools::runProbeParent(options, "/proc/self/exe");
  }
  std::fputs(kUsage, stderr);
  return 2;
}
