// Every run of a sweep checked as `flip check` would check it, before any flight starts.
#pragma once

#include "flip/common/result.hpp"
#include "flip/scenario/sweep.hpp"

#include <string>
#include <vector>

namespace flip::sweep {

// Loads every run's scenario with its overrides and checks its start and goal positions against
// its map (launch::loadChecked), noting each run's timeout_s. The error lists every distinct
// problem once, one per line: a problem an override caused names the sweep file's field
// ("<source>: axes.agents.count[1]: agents.count: ..."), any other one the first run it stopped
// ("<source>: run 006-shape=random-s1: <base>: agents.start_center: ...").
Status checkRuns(std::vector<scenario::SweepRun>& runs, const std::string& source);

}  // namespace flip::sweep
