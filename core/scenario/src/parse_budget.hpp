// A memory budget around a YAML parse. yaml-cpp 0.7 (Debian 12) allocates without end on some
// malformed inputs (a document that is just ",": found by tests/scenario/loader_fuzz_test.cpp),
// which would take the whole machine; under the budget the allocation fails with std::bad_alloc
// and the file gets a clear problem instead.
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <new>
#include <optional>
#include <string>

namespace flip::scenario::detail {

// Address space the parse may add to the process's current size: a 4 MiB file needs a few tens
// of MiB of nodes.
inline constexpr long long kParseBudgetBytes = 1LL << 30;

// Lowers the soft RLIMIT_AS to the current size plus the budget while it lives (never raises it);
// restores it afterwards. Process-wide: the scenario is loaded before any thread starts.
class ParseBudget {
 public:
  ParseBudget() {
    if (getrlimit(RLIMIT_AS, &saved_) != 0) return;
    long long pages = 0;
    if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(statm, "%lld", &pages) != 1) pages = 0;
      std::fclose(statm);
    }
    if (pages <= 0) return;
    const auto limit = static_cast<rlim_t>(pages * static_cast<long long>(sysconf(_SC_PAGESIZE)) +
                                           kParseBudgetBytes);
    if (saved_.rlim_cur != RLIM_INFINITY && saved_.rlim_cur <= limit) return;
    rlimit lowered = saved_;
    lowered.rlim_cur = limit;
    active_ = setrlimit(RLIMIT_AS, &lowered) == 0;
  }
  ~ParseBudget() {
    if (active_) setrlimit(RLIMIT_AS, &saved_);
  }
  ParseBudget(const ParseBudget&) = delete;
  ParseBudget& operator=(const ParseBudget&) = delete;

 private:
  rlimit saved_{};
  bool active_ = false;
};

inline const char* kParseBudgetMessage =
    "the YAML parser ran out of its memory budget on this text (a malformed document; yaml-cpp "
    "0.7 loops on some, e.g. a lone ',')";

}  // namespace flip::scenario::detail
