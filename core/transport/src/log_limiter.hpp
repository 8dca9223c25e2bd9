// Rate-limited warnings for dropped samples: the first few verbatim, then one summary line per
// period with counts by topic and reason, so a hostile or broken sender cannot flood the log.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>

namespace flip::transport::detail {

class LogLimiter {
 public:
  using Sink = std::function<void(std::string_view)>;

  // An empty sink writes to stderr.
  explicit LogLimiter(Sink sink, int burst = 5,
                      std::chrono::steady_clock::duration period = std::chrono::seconds(5));
  ~LogLimiter();  // writes the pending summary, if any

  // One dropped sample: `what` is "<topic>: <reason>", `detail` says from whom and why.
  void report(const std::string& what, const std::string& detail);

 private:
  void flushLocked(std::chrono::steady_clock::time_point now);

  Sink sink_;
  int burst_;
  std::chrono::steady_clock::duration period_;
  std::mutex mutex_;
  int verbatim_ = 0;
  std::chrono::steady_clock::time_point last_flush_;
  std::map<std::string, uint64_t> pending_;
};

}  // namespace flip::transport::detail
