// Small helpers shared by the benchmarks: "--name value" options, wall-clock statistics and a
// one-line JSON writer. Header-only; no dependency beyond the standard library.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace flip::bench {

// Options of the form --name value after the subcommand. Unknown names and malformed numbers are
// errors (ok() false, error() says which).
class Options {
 public:
  Options(int argc, char** argv, std::vector<std::string> known) : known_(std::move(known)) {
    for (int i = 1; i < argc; ++i) {
      const std::string name = argv[i];
      if (name.rfind("--", 0) != 0 ||
          std::find(known_.begin(), known_.end(), name.substr(2)) == known_.end()) {
        fail("unknown option '" + name + "'");
        return;
      }
      if (i + 1 >= argc) {
        fail("option '" + name + "' needs a value");
        return;
      }
      values_[name.substr(2)] = argv[++i];
    }
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  bool has(const std::string& name) const { return values_.count(name) != 0; }

  long long integer(const std::string& name, long long fallback, long long lo, long long hi) {
    if (!has(name)) return fallback;
    char* end = nullptr;
    const long long v = std::strtoll(values_[name].c_str(), &end, 10);
    if (*end != '\0' || end == values_[name].c_str() || v < lo || v > hi) {
      fail("--" + name + ": expected an integer in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "], got '" + values_[name] + "'");
      return fallback;
    }
    return v;
  }
  double real(const std::string& name, double fallback, double lo, double hi) {
    if (!has(name)) return fallback;
    char* end = nullptr;
    const double v = std::strtod(values_[name].c_str(), &end);
    if (*end != '\0' || end == values_[name].c_str() || !(v >= lo && v <= hi)) {
      std::ostringstream os;
      os << "--" << name << ": expected a number in [" << lo << ", " << hi << "], got '"
         << values_[name] << "'";
      fail(os.str());
      return fallback;
    }
    return v;
  }

 private:
  void fail(const std::string& message) {
    if (error_.empty()) error_ = message;
  }
  std::vector<std::string> known_;
  std::map<std::string, std::string> values_;
  std::string error_;
};

// Wall-clock samples in milliseconds.
class Timings {
 public:
  using Clock = std::chrono::steady_clock;
  void add(Clock::duration d) {
    ms_.push_back(std::chrono::duration<double, std::milli>(d).count());
  }
  double mean() const {
    double s = 0.0;
    for (const double v : ms_) s += v;
    return ms_.empty() ? 0.0 : s / ms_.size();
  }
  double max() const { return ms_.empty() ? 0.0 : *std::max_element(ms_.begin(), ms_.end()); }
  double min() const { return ms_.empty() ? 0.0 : *std::min_element(ms_.begin(), ms_.end()); }
  double stddev() const {
    if (ms_.size() < 2) return 0.0;
    const double m = mean();
    double s = 0.0;
    for (const double v : ms_) s += (v - m) * (v - m);
    return std::sqrt(s / (ms_.size() - 1));
  }
  double percentile(double p) const {
    if (ms_.empty()) return 0.0;
    std::vector<double> v = ms_;
    std::sort(v.begin(), v.end());
    const auto k = static_cast<std::size_t>(std::lround(p * (v.size() - 1)));
    return v[std::min(k, v.size() - 1)];
  }

 private:
  std::vector<double> ms_;
};

// CPU time of the calling thread (POSIX CLOCK_THREAD_CPUTIME_ID): unlike the wall clock it does not
// count the time the thread waits for a core, so it is the number to compare on a loaded machine.
inline std::chrono::nanoseconds threadCpuTime() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

// Builds {"key": value, ...} in insertion order; numbers with enough digits to compare runs.
class JsonLine {
 public:
  JsonLine& add(const std::string& key, const std::string& value) {
    return raw(key, "\"" + value + "\"");
  }
  JsonLine& add(const std::string& key, double value) {
    std::ostringstream os;
    os.precision(6);
    if (std::isfinite(value))
      os << value;
    else
      os << "null";
    return raw(key, os.str());
  }
  JsonLine& add(const std::string& key, long long value) { return raw(key, std::to_string(value)); }
  JsonLine& add(const std::string& key, int value) { return raw(key, std::to_string(value)); }
  JsonLine& add(const std::string& key, bool value) { return raw(key, value ? "true" : "false"); }
  std::string str() const { return "{" + body_ + "}"; }
  void print() const { std::printf("%s\n", str().c_str()); }

 private:
  JsonLine& raw(const std::string& key, const std::string& value) {
    if (!body_.empty()) body_ += ", ";
    body_ += "\"" + key + "\": " + value;
    return *this;
  }
  std::string body_;
};

}  // namespace flip::bench
