#include "flip/report/series.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace flip::report {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

double reduce(const std::vector<double>& values, std::size_t begin, std::size_t end, Reduce how) {
  double acc = kNaN;
  std::size_t n = 0;
  for (std::size_t i = begin; i < end && i < values.size(); ++i) {
    const double v = values[i];
    if (!std::isfinite(v)) continue;
    ++n;
    if (n == 1 || how == Reduce::kLast) {
      acc = v;
    } else if (how == Reduce::kMean) {
      acc += v;
    } else {
      acc = how == Reduce::kMin ? std::min(acc, v) : std::max(acc, v);
    }
  }
  if (how == Reduce::kMean && n > 0) acc /= static_cast<double>(n);
  return acc;
}

}  // namespace

Series downsample(const Series& series, std::size_t max_points) {
  if (series.t.size() <= max_points || max_points == 0) {
    Series out = series;
    for (SeriesColumn& c : out.columns) c.values.resize(out.t.size(), kNaN);
    return out;
  }
  Series out;
  for (const SeriesColumn& c : series.columns) out.columns.push_back({c.name, {}, c.reduce});
  const double t0 = series.t.front();
  const double span = series.t.back() - t0;
  const double width = span > 0.0 ? span / static_cast<double>(max_points) : 1.0;
  std::size_t begin = 0;
  while (begin < series.t.size()) {
    const auto bucket_of = [&](double t) {  // the last time joins the last bucket
      const auto b = static_cast<long long>(std::floor((t - t0) / width));
      return std::min(b, static_cast<long long>(max_points) - 1);
    };
    const long long bucket = bucket_of(series.t[begin]);
    std::size_t end = begin + 1;
    while (end < series.t.size() && bucket_of(series.t[end]) <= bucket) ++end;
    out.t.push_back(series.t[begin]);
    for (std::size_t c = 0; c < series.columns.size(); ++c) {
      const SeriesColumn& in = series.columns[c];
      out.columns[c].values.push_back(reduce(in.values, begin, end, in.reduce));
    }
    begin = end;
  }
  return out;
}

PlanningBuckets planningBuckets(const std::vector<PlanSample>& samples, double bucket_s) {
  PlanningBuckets out;
  out.bucket_s = bucket_s;
  if (!(bucket_s > 0.0)) return out;
  std::map<long long, std::vector<double>> buckets;
  for (const PlanSample& s : samples) {
    if (!std::isfinite(s.t) || !std::isfinite(s.plan_ms)) continue;
    const auto b = std::max(0LL, static_cast<long long>(std::floor(s.t / bucket_s)));
    buckets[b].push_back(s.plan_ms);
  }
  if (buckets.empty()) return out;
  const long long last = buckets.rbegin()->first;
  for (long long b = 0; b <= last; ++b) {
    out.t.push_back(static_cast<double>(b) * bucket_s);
    const auto it = buckets.find(b);
    if (it == buckets.end()) {
      out.mean_ms.push_back(kNaN);
      out.max_ms.push_back(kNaN);
      out.replans.push_back(0.0);
      continue;
    }
    const std::vector<double>& v = it->second;
    double sum = 0.0;
    for (double x : v) sum += x;
    out.mean_ms.push_back(sum / static_cast<double>(v.size()));
    out.max_ms.push_back(*std::max_element(v.begin(), v.end()));
    out.replans.push_back(static_cast<double>(v.size()));
  }
  return out;
}

NetworkTotals networkTotals(const std::vector<NetworkSample>& samples) {
  struct Counters {
    double dropped = 0.0, delayed = 0.0, rejected = 0.0;
  };
  std::map<int, Counters> latest;
  Counters sum;
  NetworkTotals out;
  for (const NetworkSample& s : samples) {
    Counters& c = latest[s.participant];
    sum.dropped += s.dropped - c.dropped;
    sum.delayed += s.delayed - c.delayed;
    sum.rejected += s.rejected - c.rejected;
    c = {s.dropped, s.delayed, s.rejected};
    if (!out.t.empty() && out.t.back() == s.t) {
      out.dropped.back() = sum.dropped;
      out.delayed.back() = sum.delayed;
      out.rejected.back() = sum.rejected;
      continue;
    }
    out.t.push_back(s.t);
    out.dropped.push_back(sum.dropped);
    out.delayed.push_back(sum.delayed);
    out.rejected.push_back(sum.rejected);
  }
  return out;
}

}  // namespace flip::report
