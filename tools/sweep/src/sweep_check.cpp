// Checking every run of a sweep with flip_launch's own check.
#include "flip/sweep/sweep_check.hpp"

#include "flip/launch/launcher.hpp"

#include <set>
#include <sstream>

namespace flip::sweep {

Status checkRuns(std::vector<scenario::SweepRun>& runs, const std::string& source) {
  std::vector<std::string> lines;
  std::set<std::string> seen;
  for (scenario::SweepRun& run : runs) {
    std::vector<scenario::Override> overrides = run.overrides();
    for (scenario::Override& o : overrides) o.source = source + ": " + o.source;
    const Result<scenario::Scenario> loaded = launch::loadChecked(run.base, overrides);
    if (loaded) {
      run.scenario_timeout_s = loaded->timeout_s;
      continue;
    }
    std::stringstream message(loaded.error().message);
    for (std::string line; std::getline(message, line);) {
      if (line.empty() || !seen.insert(line).second) continue;
      lines.push_back(line.rfind(source + ": ", 0) == 0 ? line
                                                        : source + ": run " + run.id + ": " + line);
    }
  }
  if (lines.empty()) return {};
  std::string message;
  for (const std::string& line : lines) message += (message.empty() ? "" : "\n") + line;
  return Error{message};
}

}  // namespace flip::sweep
