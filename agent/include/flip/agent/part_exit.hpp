// When an agent on a host other than a run's first leaves by itself (docs/processes.md, "Across
// hosts"): no launcher there sees the flight end, so after the world's stop command the agent
// waits until the recorder, the first host's last process, has left the run (its summary then
// covers the whole flight, as on one host), or at most `linger_s` wall seconds. Pure, wall time.
#pragma once

#include <optional>

namespace flip::agent {

class PartExit {
 public:
  explicit PartExit(double linger_s = 30.0) : linger_s_(linger_s) {}

  // The stop command was applied at wall time `now` (later calls keep the first).
  void stopped(double now) {
    if (!stopped_at_) stopped_at_ = now;
  }
  bool stopped() const { return stopped_at_.has_value(); }
  // True when the agent should leave: stopped, and the recorder gone or the linger over.
  bool due(double now, bool recorder_present) const {
    return stopped_at_ && (!recorder_present || now - *stopped_at_ >= linger_s_);
  }

 private:
  double linger_s_;
  std::optional<double> stopped_at_;
};

}  // namespace flip::agent
