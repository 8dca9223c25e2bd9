// Scheduled kills and starts of agent and recorder processes, and the launcher's estimate of the
// sim clock.
#include "flip/launch/process_schedule.hpp"

#include <algorithm>

namespace flip::launch {

std::vector<ProcessAction> processActions(const std::vector<ProcessFault>& faults) {
  std::vector<ProcessAction> actions;
  for (const ProcessFault& f : faults) {
    if (!f.kill) {
      actions.push_back({ProcessAction::Kind::kStart, f.agent, f.at_s, false, f.process});
      continue;
    }
    actions.push_back({ProcessAction::Kind::kKill, f.agent, f.at_s, false, f.process});
    if (f.until_s) {
      actions.push_back({ProcessAction::Kind::kStart, f.agent, *f.until_s, true, f.process});
    }
  }
  std::stable_sort(
      actions.begin(), actions.end(), [](const ProcessAction& a, const ProcessAction& b) {
        if (a.at_s != b.at_s) return a.at_s < b.at_s;
        return a.kind == ProcessAction::Kind::kKill && b.kind == ProcessAction::Kind::kStart;
      });
  return actions;
}

std::set<int> lateJoiners(const std::vector<ProcessFault>& faults) {
  std::set<int> late;
  for (const ProcessFault& f : faults) {
    if (!f.kill && f.process == ScheduledProcess::kAgent) late.insert(f.agent);
  }
  return late;
}

void SimClockEstimate::observe(double wall_s, double sim_s) {
  if (last_ && sim_s == last_->sim_s) return;  // an unchanged reading says nothing new
  if (last_ && wall_s - last_->wall_s > 0.0 && sim_s > last_->sim_s) {
    previous_ = last_;
  } else {
    previous_.reset();  // the clock went back (a restarted recorder): start the rate afresh
  }
  last_ = Reading{wall_s, sim_s};
}

void SimClockEstimate::setUnobserved(bool unobserved, double wall_s) {
  if (unobserved == unobserved_) return;
  const std::optional<double> now = at(wall_s);
  unobserved_ = unobserved;
  if (!now) return;
  if (unobserved) {
    unobserved_from_ = Reading{wall_s, *now};
  } else {
    previous_.reset();  // readings resume from the estimate, at the nominal rate until two
    last_ = Reading{wall_s, *now};
  }
}

std::optional<double> SimClockEstimate::at(double wall_s) const {
  if (unobserved_ && unobserved_from_) {
    return unobserved_from_->sim_s +
           nominal_rate_ * std::max(0.0, wall_s - unobserved_from_->wall_s);
  }
  if (!last_) return std::nullopt;
  double rate = nominal_rate_;
  if (previous_) {
    // Never faster than the scenario's factor: the world paces its ticks at most at that rate.
    rate = std::min(nominal_rate_,
                    (last_->sim_s - previous_->sim_s) / (last_->wall_s - previous_->wall_s));
  }
  const double ahead = std::clamp(wall_s - last_->wall_s, 0.0, max_extrapolation_s_);
  return last_->sim_s + rate * ahead;
}

std::optional<double> SimClockEstimate::lastReading() const {
  if (!last_) return std::nullopt;
  return last_->sim_s;
}

std::size_t dueActions(const std::vector<ProcessAction>& actions, std::size_t next, double now) {
  std::size_t due = 0;
  while (next + due < actions.size() && actions[next + due].at_s <= now) ++due;
  return due;
}

}  // namespace flip::launch
