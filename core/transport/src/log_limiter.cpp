// Rate-limited warning log of the transport.
#include "log_limiter.hpp"

#include <cstdio>
#include <sstream>

namespace flip::transport::detail {

LogLimiter::LogLimiter(Sink sink, int burst, std::chrono::steady_clock::duration period)
    : sink_(std::move(sink)),
      burst_(burst),
      period_(period),
      last_flush_(std::chrono::steady_clock::now()) {
  if (!sink_) {
    sink_ = [](std::string_view line) {
      std::fprintf(stderr, "%.*s\n", static_cast<int>(line.size()), line.data());
    };
  }
}

LogLimiter::~LogLimiter() {
  std::lock_guard<std::mutex> lock(mutex_);
  flushLocked(std::chrono::steady_clock::now());
}

void LogLimiter::report(const std::string& what, const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (verbatim_ < burst_) {
    ++verbatim_;
    std::string line = "flip transport: dropped sample: " + what + " (" + detail + ")";
    if (verbatim_ == burst_) {
      line += "; further drops are summarised every few seconds";
    }
    sink_(line);
    return;
  }
  ++pending_[what];
  const auto now = std::chrono::steady_clock::now();
  if (now - last_flush_ >= period_) {
    flushLocked(now);
  }
}

void LogLimiter::flushLocked(std::chrono::steady_clock::time_point now) {
  if (pending_.empty()) {
    return;
  }
  std::ostringstream line;
  line << "flip transport: dropped samples in the last "
       << std::chrono::duration_cast<std::chrono::seconds>(now - last_flush_).count() << " s:";
  for (const auto& [what, count] : pending_) {
    line << ' ' << what << " x" << count << ';';
  }
  sink_(line.str());
  pending_.clear();
  last_flush_ = now;
}

}  // namespace flip::transport::detail
