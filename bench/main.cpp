// flip_bench: dispatches a subcommand to its benchmark (bench/benchmarks.hpp); each prints one
// JSON line. A new benchmark is one source file and one row in kCommands.
#include "benchmarks.hpp"

#include <cstdio>
#include <cstring>

namespace {

struct Command {
  const char* name;
  int (*run)(int argc, char** argv);
  const char* usage;
};

constexpr Command kCommands[] = {
    {"ofps", flip::bench::runOfpsBench,
     "ofps --agents N --stamps M --outlier-ratio R [--noise-m X] [--repeats K] [--seed S]"},
    {"plan", flip::bench::runPlanBench, "plan --agents N [--repeats K] [--seed S]"},
};

void printUsage(std::FILE* out) {
  std::fprintf(out, "usage: flip_bench <benchmark> [options]   (prints one JSON line)\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %s\n", c.usage);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    printUsage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) == 0) return c.run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "flip_bench: unknown benchmark '%s'\n", argv[1]);
  printUsage(stderr);
  return 2;
}
