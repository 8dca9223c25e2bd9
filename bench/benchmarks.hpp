// Benchmark entry points of flip_bench, one per subcommand. Each parses its own arguments (argv[0]
// is the subcommand name), prints one JSON line on stdout and returns 0, or 2 on a usage error.
#pragma once

namespace flip::bench {

// flip_bench ofps --agents N --stamps M --outlier-ratio R [--noise-m X] [--repeats K] [--seed S]
int runOfpsBench(int argc, char** argv);

// flip_bench plan --agents N [--repeats K] [--seed S] (bench/plan_bench.cpp; optional)
int runPlanBench(int argc, char** argv);

}  // namespace flip::bench
