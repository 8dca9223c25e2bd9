// When the agent replans on the sim clock: every period P at instants k P + phase, the phase
// spreading the agents over the period (docs/runtime.md, "Replanning"). Pure.
#pragma once

namespace flip::agent {

class ReplanSchedule {
 public:
  // `phase_s` in [0, period_s): agent i of N uses P i / N in paced runs, 0 in lockstep.
  ReplanSchedule(double period_s, double phase_s) : period_s_(period_s), phase_s_(phase_s) {}

  bool due(double now) const { return now + 1e-9 >= next_s_; }
  // After a replan at `now`: the next instant of the schedule strictly after it (a slow cycle
  // skips the instants it missed).
  void advanceAfter(double now);
  // A conflict seen at `now`: the next replan comes at once, but not sooner than min_gap_s after
  // the last one (a run of conflicting samples costs one extra plan per gap at most). The grid
  // resumes after it.
  void expedite(double now, double min_gap_s);
  // One period from `now`, off the grid (the stopped agent's slow heartbeat).
  void delay(double now) { next_s_ = now + period_s_; }
  double next() const { return next_s_; }

 private:
  double period_s_;
  double phase_s_;
  double next_s_ = 0.0;
  double last_s_ = -1e300;  // the last replan (advanceAfter)
};

}  // namespace flip::agent
