// `flip_launch run SCENARIO --hosts FILE`: one run across several hosts (docs/processes.md,
// "Across hosts"). Each host's part is a `flip_launch run --part K/P` started there (directly, over
// ssh or behind a command prefix) with a copy of the scenario as flown; the parts find each other
// over DDS unicast. Ctrl-C, a failed part or the timeout stops every part (end of its standard
// input); afterwards every part's run directory is fetched and merged into this one's.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "flip/launch/hosts_file.hpp"
#include "flip/launch/options.hpp"

namespace flip::launch {

// The command line that runs the shell command `command` on `host`: `sh -c` locally, behind the
// exec prefix, or `ssh -T` (no prompt, no terminal; the remote shell runs it).
std::vector<std::string> commandOn(const HostEntry& host, const std::string& command);
// `word` quoted for a POSIX shell.
std::string shellQuoted(const std::string& word);

// Runs the whole life cycle; returns flip_launch's exit status (as `run`).
int runAcrossHosts(const LaunchOptions& options, std::ostream& out, std::ostream& err);

}  // namespace flip::launch
