// Typed writers and readers of the runtime's topics. T is one of the message types of
// messages.hpp (or RawTrajectory, writer only); the DDS entities behind them stay in the .cpp.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "flip/common/result.hpp"
#include "flip/protocol/run_layout.hpp"
#include "flip/protocol/sender_id.hpp"
#include "flip/protocol/validation.hpp"

namespace flip::transport {

enum class WaitResult {
  kData,     // a sample is available (take it: the condition stays set until taken)
  kTimeout,  // nothing arrived within the timeout
  kWoken,    // Participant::wake() was called
};
const char* toString(WaitResult result);

namespace detail {
template <typename T>
struct WriterImpl;
template <typename T>
struct ReaderImpl;
}  // namespace detail

template <typename T>
class Writer {
 public:
  explicit Writer(std::unique_ptr<detail::WriterImpl<T>> impl);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Converts and writes one sample; sets its wall_stamp_ns (and, for trajectories, the
  // participant's NetworkStats). Errors: "rt/flip/<topic>: write failed (<DDS return code>)".
  // Does not validate: a process publishes what it computed (readers validate).
  Status publish(const T& sample);
  uint32_t matchedReaders() const;  // readers of other participants currently matched
  const std::string& topic() const;

 private:
  std::unique_ptr<detail::WriterImpl<T>> impl_;
};

template <typename T>
class Reader {
 public:
  explicit Reader(std::unique_ptr<detail::ReaderImpl<T>> impl);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes every available sample and never blocks. Appends the accepted ones to `out` (and their
  // metadata to `infos` if given); drops, counts and logs (rate-limited) the invalid ones. Samples
  // of this reader's own participant are skipped silently. Returns the number appended.
  size_t take(std::vector<T>& out, std::vector<protocol::ReceiveInfo>* infos = nullptr);
  // Blocks until this reader has data, Participant::wake() is called, or the timeout passes.
  // One thread at a time (a Fast DDS WaitSet has a single waiter).
  WaitResult wait(std::chrono::nanoseconds timeout);
  // The receiver's sim time (s) for the trajectory start-time window; NaN (the default) skips it.
  void setSimTime(double now);
  protocol::RejectionCounts counts() const;  // accepted and dropped by reason, since creation
  uint32_t matchedWriters() const;           // writers of other participants currently matched
  const std::string& topic() const;

 private:
  std::unique_ptr<detail::ReaderImpl<T>> impl_;
};

}  // namespace flip::transport
