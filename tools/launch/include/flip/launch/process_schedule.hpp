// The processes the launcher kills and starts during a run (the scenario's kill and late_join
// faults of agents and the kills of the recorder, docs/scenario_format.md), and the sim clock it
// times them on: the recorder's progress.json, extrapolated between its updates. Pure: no files,
// no processes.
#pragma once

#include <cstddef>
#include <optional>
#include <set>
#include <vector>

namespace flip::launch {

enum class ScheduledProcess { kAgent, kWorld, kRecorder };

struct ProcessAction {
  enum class Kind { kKill, kStart };
  Kind kind = Kind::kKill;
  int agent = 0;      // kAgent only
  double at_s = 0.0;  // sim time, seconds
  // kStart of a killed process: an agent whose body is flying (flip_agent --rejoin), a world
  // that takes up its checkpoint (flip_world --resume) or a recorder that appends to the run's
  // files (flip_recorder --resume).
  bool rejoin = false;
  ScheduledProcess process = ScheduledProcess::kAgent;
  bool operator==(const ProcessAction&) const = default;
};

// One scenario process fault, as the launcher's caller translates it.
struct ProcessFault {
  bool kill = true;  // false: a late join at at_s (agents only)
  int agent = 0;     // kAgent only
  double at_s = 0.0;
  std::optional<double> until_s;  // kill only: restart time (required for world and recorder)
  ScheduledProcess process = ScheduledProcess::kAgent;
};

// The actions of `faults` in time order (a kill before a start at the same time).
std::vector<ProcessAction> processActions(const std::vector<ProcessFault>& faults);
// Agents whose first process starts during the flight.
std::set<int> lateJoiners(const std::vector<ProcessFault>& faults);

// Sim time from readings of the recorder's sim clock (wall seconds of the launcher, sim seconds),
// extrapolated at the rate of the last two distinct readings (or `nominal_rate`, the scenario's
// real-time factor, until there are two; never above it, as the world paces at most at that
// rate), never further than `max_extrapolation_s` of wall time
// past the last reading: a stalled recorder must not let the launcher run ahead of the flight.
// While the world or the recorder is down on schedule there are no readings, and the flight goes
// on (the agents keep time themselves, at the scenario's factor): then the estimate goes on at the
// nominal rate from where it was when the process went down (setUnobserved), and afterwards from
// where that took it.
class SimClockEstimate {
 public:
  explicit SimClockEstimate(double nominal_rate, double max_extrapolation_s = 2.0)
      : nominal_rate_(nominal_rate), max_extrapolation_s_(max_extrapolation_s) {}
  void observe(double wall_s, double sim_s);
  void setUnobserved(bool unobserved, double wall_s);
  std::optional<double> at(double wall_s) const;  // none before the first reading
  std::optional<double> lastReading() const;      // the sim time last observed

 private:
  struct Reading {
    double wall_s;
    double sim_s;
  };
  double nominal_rate_;
  double max_extrapolation_s_;
  bool unobserved_ = false;
  std::optional<Reading> unobserved_from_;
  std::optional<Reading> previous_;
  std::optional<Reading> last_;
};

// The next actions due at sim time `now`, from `next` on; returns how many are due.
std::size_t dueActions(const std::vector<ProcessAction>& actions, std::size_t next, double now);

}  // namespace flip::launch
