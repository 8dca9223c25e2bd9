// Tests of the emulated network's link model (no DDS): loss and delay statistics, Gilbert-Elliott
// bursts, determinism per (seed, link, channel), rules, counters and parameter checks.
#include "flip/protocol/link_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace flip::protocol {
namespace {

constexpr int kSamples = 200000;

std::vector<Verdict> run(LinkModel model, int n) {
  std::vector<Verdict> verdicts(static_cast<size_t>(n));
  for (Verdict& v : verdicts) {
    v = model.next();
  }
  return verdicts;
}

double lossRate(const std::vector<Verdict>& verdicts) {
  double dropped = 0;
  for (const Verdict& v : verdicts) {
    dropped += v.drop ? 1.0 : 0.0;
  }
  return dropped / static_cast<double>(verdicts.size());
}

// Mean length of runs of consecutive drops.
double meanBurstLength(const std::vector<Verdict>& verdicts) {
  int runs = 0;
  int dropped = 0;
  bool in_run = false;
  for (const Verdict& v : verdicts) {
    dropped += v.drop ? 1 : 0;
    runs += (v.drop && !in_run) ? 1 : 0;
    in_run = v.drop;
  }
  return runs > 0 ? static_cast<double>(dropped) / runs : 0.0;
}

TEST(LinkModelTest, LossRateMatchesTheSetting) {
  for (double loss : {0.05, 0.2, 0.5}) {
    LinkParams p;
    p.loss = loss;
    const double rate = lossRate(run(LinkModel(p, 11, 1, 2, Channel::kUserData), kSamples));
    EXPECT_NEAR(rate, loss, 0.01) << "loss " << loss;
    EXPECT_NEAR(p.expectedLoss(), loss, 1e-12);
  }
}

TEST(LinkModelTest, DelayMatchesMeanAndJitter) {
  LinkParams p;
  p.latency_mean_s = 0.1;
  p.latency_jitter_s = 0.01;
  const std::vector<Verdict> verdicts = run(LinkModel(p, 5, 0, 3, Channel::kUserData), kSamples);
  double sum = 0.0;
  double sum_sq = 0.0;
  for (const Verdict& v : verdicts) {
    ASSERT_FALSE(v.drop);
    sum += v.delay_s;
    sum_sq += v.delay_s * v.delay_s;
  }
  const double mean = sum / kSamples;
  const double stddev = std::sqrt(sum_sq / kSamples - mean * mean);
  EXPECT_NEAR(mean, 0.1, 5e-4);
  EXPECT_NEAR(stddev, 0.01, 5e-4);
}

TEST(LinkModelTest, JitterNeverProducesANegativeDelay) {
  LinkParams p;
  p.latency_mean_s = 0.001;
  p.latency_jitter_s = 0.01;
  int zero = 0;
  for (const Verdict& v : run(LinkModel(p, 3, 4, 5, Channel::kUserData), 10000)) {
    ASSERT_GE(v.delay_s, 0.0);
    zero += v.delay_s == 0.0 ? 1 : 0;
  }
  EXPECT_GT(zero, 3000);  // about 46 % of a N(1 ms, 10 ms) falls below 0 and is truncated
}

TEST(LinkModelTest, GilbertElliottLossMatchesTheStationaryRate) {
  LinkParams p;
  p.burst_enter = 0.01;
  p.burst_exit = 0.2;
  p.burst_loss = 1.0;
  const double expected = 0.01 / 0.21;
  EXPECT_NEAR(p.expectedLoss(), expected, 1e-12);
  const std::vector<Verdict> verdicts = run(LinkModel(p, 21, 2, 1, Channel::kUserData), kSamples);
  EXPECT_NEAR(lossRate(verdicts), expected, 0.006);
  for (const Verdict& v : verdicts) {
    ASSERT_EQ(v.drop, v.burst);  // no independent loss configured
  }
}

TEST(LinkModelTest, GilbertElliottLossesComeInBurstsUnlikeIndependentLoss) {
  LinkParams bursty;
  bursty.burst_enter = 0.01;
  bursty.burst_exit = 0.2;  // mean burst 5 datagrams
  LinkParams independent;
  independent.loss = bursty.expectedLoss();
  const double burst_len =
      meanBurstLength(run(LinkModel(bursty, 8, 1, 0, Channel::kUserData), kSamples));
  const double indep_len =
      meanBurstLength(run(LinkModel(independent, 8, 1, 0, Channel::kUserData), kSamples));
  EXPECT_NEAR(burst_len, 5.0, 0.5);
  EXPECT_NEAR(indep_len, 1.0 / (1.0 - independent.loss), 0.05);
}

TEST(LinkModelTest, CombinesBurstAndIndependentLoss) {
  LinkParams p;
  p.loss = 0.1;
  p.burst_enter = 0.02;
  p.burst_exit = 0.25;
  p.burst_loss = 0.8;
  EXPECT_NEAR(lossRate(run(LinkModel(p, 99, 7, 8, Channel::kUserData), kSamples)), p.expectedLoss(),
              0.01);
}

TEST(LinkModelTest, SameSeedAndLinkGiveTheSameVerdicts) {
  LinkParams p;
  p.loss = 0.3;
  p.latency_mean_s = 0.05;
  p.latency_jitter_s = 0.01;
  p.burst_enter = 0.05;
  p.burst_exit = 0.3;
  const auto a = run(LinkModel(p, 1234, 3, 9, Channel::kUserData), 5000);
  const auto b = run(LinkModel(p, 1234, 3, 9, Channel::kUserData), 5000);
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].drop, b[i].drop) << i;
    ASSERT_EQ(a[i].delay_s, b[i].delay_s) << i;
  }
}

TEST(LinkModelTest, SeedsLinksAndChannelsGiveIndependentStreams) {
  LinkParams p;
  p.loss = 0.5;
  auto pattern = [&p](uint64_t seed, uint32_t from, uint32_t to, Channel c) {
    std::vector<bool> drops;
    for (const Verdict& v : run(LinkModel(p, seed, from, to, c), 256)) {
      drops.push_back(v.drop);
    }
    return drops;
  };
  const auto base = pattern(1, 3, 9, Channel::kUserData);
  EXPECT_NE(base, pattern(2, 3, 9, Channel::kUserData));
  EXPECT_NE(base, pattern(1, 9, 3, Channel::kUserData));
  EXPECT_NE(base, pattern(1, 3, 8, Channel::kUserData));
  EXPECT_NE(base, pattern(1, 3, 9, Channel::kMetatraffic));
}

TEST(LinkModelTest, RulesMatchInOrderAndFallBackToTheDefaults) {
  NetworkEmulation e;
  e.defaults.loss = 0.1;
  LinkRule cut{3, kAnyParticipant, {}};
  cut.params.loss = 1.0;
  LinkRule slow{kAnyParticipant, 5, {}};
  slow.params.latency_mean_s = 0.2;
  e.rules = {cut, slow};
  EXPECT_EQ(e.paramsFor(3, 5).loss, 1.0);  // first match wins
  EXPECT_EQ(e.paramsFor(4, 5).latency_mean_s, 0.2);
  EXPECT_EQ(e.paramsFor(4, 6).loss, 0.1);
}

TEST(LinkModelTest, TheSimulatorsLinksTakeOnlyRulesNamingIt) {
  NetworkEmulation e;
  e.enabled = true;
  e.simulator = 10;
  e.defaults.loss = 0.3;
  LinkRule cut{3, kAnyParticipant, {}};
  cut.params.loss = 1.0;
  LinkRule to_simulator{4, 10, {}};
  to_simulator.params.latency_mean_s = 0.2;
  e.rules = {cut, to_simulator};
  EXPECT_EQ(e.paramsFor(3, 5).loss, 1.0);
  EXPECT_EQ(e.ruleFor(3, 10, 0.0), -1);  // the wildcard does not reach the simulator
  EXPECT_FALSE(e.paramsFor(3, 10).impaired());
  EXPECT_FALSE(e.paramsFor(10, 3).impaired());  // nor do the defaults, either way
  EXPECT_EQ(e.paramsFor(4, 10).latency_mean_s, 0.2);
  EXPECT_EQ(e.paramsFor(5, 6).loss, 0.3);
  NetworkEmulator at_simulator(e, 10);
  NetworkEmulator at_agent(e, 5);
  int lost_at_simulator = 0;
  int lost_at_agent = 0;
  for (int i = 0; i < 200; ++i) {
    lost_at_simulator += at_simulator.onDatagram(3, Channel::kUserData).drop ? 1 : 0;
    lost_at_agent += at_agent.onDatagram(3, Channel::kUserData).drop ? 1 : 0;
  }
  EXPECT_EQ(lost_at_simulator, 0);
  EXPECT_EQ(lost_at_agent, 200);
}

TEST(LinkModelTest, AWindowedRuleAppliesOnlyInsideItsSimTimeWindow) {
  NetworkEmulation e;
  e.enabled = true;
  e.defaults.loss = 0.0;
  LinkRule cut{3, kAnyParticipant, {}};
  cut.params.loss = 1.0;
  cut.from_s = 6.0;
  cut.until_s = 14.0;
  e.rules = {cut};
  EXPECT_EQ(e.ruleFor(3, 0, 5.99), -1);
  EXPECT_EQ(e.ruleFor(3, 0, 6.0), 0);
  EXPECT_EQ(e.ruleFor(3, 0, 13.99), 0);
  EXPECT_EQ(e.ruleFor(3, 0, 14.0), -1);
  EXPECT_EQ(e.ruleFor(4, 0, 10.0), -1);
  NetworkEmulator emulator(e, 0);
  auto drops = [&](double now) {
    emulator.setSimTime(now);
    int n = 0;
    for (int i = 0; i < 100; ++i) n += emulator.onDatagram(3, Channel::kUserData).drop ? 1 : 0;
    return n;
  };
  EXPECT_EQ(drops(0.0), 0);
  EXPECT_EQ(drops(7.0), 100);
  EXPECT_EQ(drops(20.0), 0);  // the window is over: the link is back to the defaults
  EXPECT_EQ(emulator.counters().by_sender.at(3).dropped(), 100u);
  EXPECT_TRUE(checkNetworkEmulation(e).ok());
  e.rules[0].until_s = 6.0;
  EXPECT_FALSE(checkNetworkEmulation(e).ok());
}

TEST(LinkModelTest, EmulatorCountsPerSenderAndInTotal) {
  NetworkEmulation e;
  e.enabled = true;
  e.seed = 4;
  e.defaults.loss = 0.25;
  e.defaults.latency_mean_s = 0.01;
  NetworkEmulator emulator(e, 0);
  uint64_t drops1 = 0;
  for (int i = 0; i < 4000; ++i) {
    drops1 += emulator.onDatagram(1, Channel::kUserData).drop ? 1 : 0;
    emulator.onDatagram(2, Channel::kUserData);
  }
  const NetworkCounters& c = emulator.counters();
  EXPECT_EQ(c.total.received, 8000u);
  EXPECT_EQ(c.by_sender.at(1).received, 4000u);
  EXPECT_EQ(c.by_sender.at(1).dropped(), drops1);
  EXPECT_EQ(c.total.dropped(), c.by_sender.at(1).dropped() + c.by_sender.at(2).dropped());
  EXPECT_EQ(c.total.delayed + c.total.dropped(), c.total.received);
  EXPECT_NEAR(c.total.delayMean(), 0.01, 1e-12);
  EXPECT_NEAR(static_cast<double>(c.total.dropped()) / 8000.0, 0.25, 0.03);
}

TEST(LinkModelTest, DisabledEmulationPassesEverythingAndStillCounts) {
  NetworkEmulation e;
  e.defaults.loss = 1.0;
  NetworkEmulator emulator(e, 0);
  for (int i = 0; i < 100; ++i) {
    ASSERT_FALSE(emulator.onDatagram(1, Channel::kUserData).drop);
  }
  EXPECT_EQ(emulator.counters().total.received, 100u);
  EXPECT_EQ(emulator.counters().total.dropped(), 0u);
}

TEST(LinkModelTest, MetatrafficAndForeignDatagramsPassWhenExempted) {
  NetworkEmulation e;
  e.enabled = true;
  e.defaults.loss = 1.0;
  e.impair_metatraffic = false;
  NetworkEmulator emulator(e, 0);
  EXPECT_FALSE(emulator.onDatagram(1, Channel::kMetatraffic).drop);
  EXPECT_TRUE(emulator.onDatagram(1, Channel::kUserData).drop);
  EXPECT_FALSE(emulator.onDatagram(std::nullopt, Channel::kUserData).drop);
  EXPECT_EQ(emulator.counters().foreign, 1u);
  e.impair_foreign = true;
  emulator.reset(e);
  EXPECT_TRUE(emulator.onDatagram(std::nullopt, Channel::kUserData).drop);
  EXPECT_EQ(emulator.counters().total.received, 4u);  // reset keeps the counters
}

TEST(LinkModelTest, ImpairmentsWaitForTheClockWhenAskedAndStayOnOnceItStarted) {
  NetworkEmulation e;
  e.enabled = true;
  e.defaults.loss = 1.0;
  e.from_clock_start = true;
  NetworkEmulator emulator(e, 0);
  EXPECT_FALSE(emulator.onDatagram(1, Channel::kMetatraffic).drop);  // discovery: clean
  EXPECT_FALSE(emulator.onDatagram(1, Channel::kUserData).drop);
  emulator.clockStarted();
  EXPECT_TRUE(emulator.onDatagram(1, Channel::kMetatraffic).drop);
  EXPECT_TRUE(emulator.onDatagram(1, Channel::kUserData).drop);
  emulator.reset(e);  // new parameters mid-run: the clock has still started
  EXPECT_TRUE(emulator.onDatagram(1, Channel::kUserData).drop);
  EXPECT_EQ(emulator.counters().total.received, 5u);
  EXPECT_EQ(emulator.counters().total.dropped(), 3u);
}

TEST(LinkModelTest, RejectsInvalidParametersNamingTheField) {
  LinkParams p;
  EXPECT_TRUE(checkLinkParams(p).ok());
  p.loss = 1.5;
  Status s = checkLinkParams(p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("loss"), std::string::npos);
  p = {};
  p.latency_jitter_s = std::nan("");
  EXPECT_FALSE(checkLinkParams(p).ok());
  p = {};
  p.burst_enter = 0.1;
  p.burst_exit = 0.0;
  EXPECT_FALSE(checkLinkParams(p).ok());
  NetworkEmulation e;
  e.rules.push_back({0, 1, {}});
  e.rules[0].params.latency_mean_s = -1;
  s = checkNetworkEmulation(e);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("rules[0].latency_mean_s"), std::string::npos);
}

}  // namespace
}  // namespace flip::protocol
