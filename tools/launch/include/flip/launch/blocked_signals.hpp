// The signals a supervising loop waits for (SIGINT, SIGTERM, SIGHUP, SIGCHLD), blocked while it
// lives so they are taken with sigtimedwait instead of interrupting system calls.
#pragma once

#include <signal.h>

#include <ctime>

namespace flip::launch {

// Blocks the signals; restores the previous mask when destroyed.
class BlockedSignals {
 public:
  BlockedSignals() {
    sigemptyset(&set_);
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGCHLD}) sigaddset(&set_, sig);
    sigprocmask(SIG_BLOCK, &set_, &previous_);
  }
  ~BlockedSignals() {
    // Drop what is still pending (late SIGCHLDs) before unblocking, so nothing fires afterwards.
    timespec zero{0, 0};
    while (sigtimedwait(&set_, nullptr, &zero) > 0) {
    }
    sigprocmask(SIG_SETMASK, &previous_, nullptr);
  }
  BlockedSignals(const BlockedSignals&) = delete;
  BlockedSignals& operator=(const BlockedSignals&) = delete;

  // Waits up to `seconds`; returns the signal number, or 0 on timeout.
  int wait(double seconds) const {
    timespec t{static_cast<time_t>(seconds),
               static_cast<long>((seconds - static_cast<time_t>(seconds)) * 1e9)};
    const int sig = sigtimedwait(&set_, nullptr, &t);
    return sig > 0 ? sig : 0;
  }

 private:
  sigset_t set_;
  sigset_t previous_;
};

inline bool isStopSignal(int sig) { return sig == SIGINT || sig == SIGTERM || sig == SIGHUP; }

}  // namespace flip::launch
