// Plot series from the run's tables (pure): downsampling over time that keeps what matters
// (a dip of the agent distance stays a dip), planning time per time bucket, and the network's
// cumulative drop counters summed over the processes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace flip::report {

// How the rows of one time bucket become the bucket's value. NaN rows are left out; a bucket with
// none is NaN.
enum class Reduce { kMean, kMin, kMax, kLast };

struct SeriesColumn {
  std::string name;
  std::vector<double> values;  // one per time
  Reduce reduce = Reduce::kMean;
};

struct Series {
  std::vector<double> t;
  std::vector<SeriesColumn> columns;
};

// Unchanged when it has at most max_points times; otherwise max_points buckets of equal time
// span, each at the time of its first row, each column reduced its own way. Times must be
// ascending; columns as long as t (shorter ones are padded with NaN).
Series downsample(const Series& series, std::size_t max_points);

// One replan: when it was received and how long it took.
struct PlanSample {
  double t = 0.0;
  double plan_ms = 0.0;
};

// Planning time per bucket of bucket_s sim seconds from t = 0 (replans at t < 0 join the first):
// t = the bucket's start, the mean and maximum plan_ms and the count; buckets with no replan are
// NaN (count 0), up to the last replan's bucket.
struct PlanningBuckets {
  double bucket_s = 0.0;
  std::vector<double> t, mean_ms, max_ms, replans;
};
PlanningBuckets planningBuckets(const std::vector<PlanSample>& samples, double bucket_s);

// One network.csv line: a participant's cumulative counters at a sim time.
struct NetworkSample {
  double t = 0.0;
  int participant = 0;
  double dropped = 0.0, delayed = 0.0, rejected = 0.0;
};

// After each line, the sum over participants of each one's latest counters (lines in file
// order, at most one point per distinct time: the last line of a time wins).
struct NetworkTotals {
  std::vector<double> t, dropped, delayed, rejected;
};
NetworkTotals networkTotals(const std::vector<NetworkSample>& samples);

}  // namespace flip::report
