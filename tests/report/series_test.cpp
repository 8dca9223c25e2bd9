#include "flip/report/series.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flip::report {
namespace {

const double kNaN = std::nan("");

TEST(SeriesTest, ShortSeriesAreKeptAsTheyAre) {
  const Series in{{0, 1, 2}, {{"a", {1, 2, 3}, Reduce::kMean}}};
  const Series out = downsample(in, 10);
  EXPECT_EQ(out.t, in.t);
  EXPECT_EQ(out.columns[0].values, in.columns[0].values);
}

TEST(SeriesTest, DownsamplingKeepsTheDipOfAMinimumColumnAndAveragesTheOthers) {
  Series in;
  in.columns = {{"distance", {}, Reduce::kMin},
                {"error", {}, Reduce::kMean},
                {"colliding", {}, Reduce::kMax}};
  for (int i = 0; i < 1000; ++i) {
    in.t.push_back(i * 0.1);
    in.columns[0].values.push_back(i == 517 ? 0.05 : 1.0);  // one short dip
    in.columns[1].values.push_back(i % 2 == 0 ? 1.0 : 3.0);
    in.columns[2].values.push_back(i == 700 ? 2.0 : (i == 701 ? kNaN : 0.0));
  }
  const Series out = downsample(in, 50);
  ASSERT_EQ(out.t.size(), 50u);
  double min_distance = 1e9, max_colliding = 0.0;
  for (std::size_t i = 0; i < out.t.size(); ++i) {
    min_distance = std::min(min_distance, out.columns[0].values[i]);
    max_colliding = std::max(max_colliding, out.columns[2].values[i]);
    EXPECT_NEAR(out.columns[1].values[i], 2.0, 0.1);  // about 20 rows of 1 and 3 alternating
  }
  EXPECT_EQ(min_distance, 0.05);
  EXPECT_EQ(max_colliding, 2.0);
  EXPECT_EQ(out.t.front(), 0.0);
}

TEST(SeriesTest, AllNaNBucketsStayNaN) {
  Series in{{}, {{"a", {}, Reduce::kMean}}};
  for (int i = 0; i < 100; ++i) {
    in.t.push_back(i);
    in.columns[0].values.push_back(i < 50 ? kNaN : 1.0);
  }
  const Series out = downsample(in, 10);
  EXPECT_TRUE(std::isnan(out.columns[0].values.front()));
  EXPECT_EQ(out.columns[0].values.back(), 1.0);
}

TEST(SeriesTest, PlanningBucketsHaveMeanMaxAndCountAndGapsAreNaN) {
  const PlanningBuckets b =
      planningBuckets({{0.1, 2.0}, {0.2, 4.0}, {-1.0, 1.0}, {1.7, 10.0}, {kNaN, 5.0}}, 0.5);
  ASSERT_EQ(b.t.size(), 4u);  // buckets 0, 0.5, 1.0, 1.5
  EXPECT_EQ(b.t[3], 1.5);
  EXPECT_NEAR(b.mean_ms[0], 7.0 / 3.0, 1e-12);  // the replan before the start joins bucket 0
  EXPECT_EQ(b.max_ms[0], 4.0);
  EXPECT_EQ(b.replans[0], 3.0);
  EXPECT_TRUE(std::isnan(b.mean_ms[1]));
  EXPECT_EQ(b.replans[1], 0.0);
  EXPECT_EQ(b.max_ms[3], 10.0);
}

TEST(SeriesTest, NetworkTotalsSumEachParticipantsLatestCounters) {
  const NetworkTotals n = networkTotals({{0.0, 1, 5, 1, 0},
                                         {0.0, 2, 3, 0, 1},
                                         {1.0, 1, 8, 1, 0},     // participant 1: +3
                                         {2.0, 2, 10, 2, 1}});  // participant 2: +7, +2
  ASSERT_EQ(n.t, (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_EQ(n.dropped, (std::vector<double>{8, 11, 18}));
  EXPECT_EQ(n.delayed, (std::vector<double>{1, 1, 3}));
  EXPECT_EQ(n.rejected, (std::vector<double>{1, 1, 1}));
}

}  // namespace
}  // namespace flip::report
