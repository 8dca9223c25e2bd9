// Link models of the emulated network: seeded xoshiro256** streams per (seed, link, channel),
// a Gilbert-Elliott chain for bursts, independent loss and a truncated-normal latency.
#include "flip/protocol/link_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace flip::protocol {
namespace {

uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

Status fieldError(const std::string& prefix, const char* field, const char* rule, double value) {
  std::ostringstream out;
  out << prefix << field << ": " << rule << ", got " << value;
  return Error{out.str()};
}

Status checkLink(const LinkParams& p, const std::string& prefix) {
  struct Field {
    const char* name;
    double value;
    bool probability;
  };
  const Field fields[] = {{"latency_mean_s", p.latency_mean_s, false},
                          {"latency_jitter_s", p.latency_jitter_s, false},
                          {"loss", p.loss, true},
                          {"burst_enter", p.burst_enter, true},
                          {"burst_exit", p.burst_exit, true},
                          {"burst_loss", p.burst_loss, true}};
  for (const Field& f : fields) {
    if (!std::isfinite(f.value) || f.value < 0.0) {
      return fieldError(prefix, f.name, "must be finite and >= 0", f.value);
    }
    if (f.probability && f.value > 1.0) {
      return fieldError(prefix, f.name, "must be a probability in [0, 1]", f.value);
    }
  }
  if (p.burst_enter > 0.0 && p.burst_exit <= 0.0) {
    return fieldError(prefix, "burst_exit", "must be > 0 when burst_enter > 0 (bursts never end)",
                      p.burst_exit);
  }
  return Status::success();
}

}  // namespace

bool LinkParams::impaired() const {
  return latency_mean_s > 0.0 || latency_jitter_s > 0.0 || loss > 0.0 ||
         (burst_enter > 0.0 && burst_loss > 0.0);
}

double LinkParams::expectedLoss() const {
  const double bad = burst_enter > 0.0 ? burst_enter / (burst_enter + burst_exit) : 0.0;
  const double burst = bad * burst_loss;
  return burst + (1.0 - burst) * loss;
}

Status checkLinkParams(const LinkParams& params) { return checkLink(params, ""); }

int NetworkEmulation::ruleFor(uint32_t from, uint32_t to, double now) const {
  for (size_t i = 0; i < rules.size(); ++i) {
    const LinkRule& r = rules[i];
    const bool wildcard_on_simulator = simulator && ((from == *simulator && r.wildcardFrom()) ||
                                                     (to == *simulator && r.wildcardTo()));
    if (r.matches(from, to, now) && !wildcard_on_simulator) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

const LinkParams& NetworkEmulation::paramsFor(uint32_t from, uint32_t to, double now) const {
  static const LinkParams kUnimpaired;
  const int rule = ruleFor(from, to, now);
  if (rule >= 0) {
    return rules[static_cast<size_t>(rule)].params;
  }
  return simulator && (from == *simulator || to == *simulator) ? kUnimpaired : defaults;
}

Status checkNetworkEmulation(const NetworkEmulation& emulation) {
  if (Status s = checkLink(emulation.defaults, "defaults."); !s) {
    return s;
  }
  for (size_t i = 0; i < emulation.rules.size(); ++i) {
    const std::string prefix = "rules[" + std::to_string(i) + "].";
    if (Status s = checkLink(emulation.rules[i].params, prefix); !s) {
      return s;
    }
    const LinkRule& r = emulation.rules[i];
    if (std::isnan(r.from_s) || std::isnan(r.until_s) || !(r.from_s < r.until_s)) {
      return fieldError(prefix, "until_s", "must be after from_s", r.until_s);
    }
  }
  return Status::success();
}

LinkModel::LinkModel(const LinkParams& params, uint64_t seed, uint32_t from, uint32_t to,
                     Channel channel)
    : params_(params) {
  uint64_t x = seed;
  uint64_t h = splitmix64(x);
  x = h ^ (uint64_t{from} << 32 | to);
  h = splitmix64(x);
  x = h ^ (static_cast<uint64_t>(channel) + 1) * 0xD1B54A32D192ED03ull;
  for (uint64_t& s : state_) {
    s = splitmix64(x);
  }
}

double LinkModel::uniform() {
  // xoshiro256** (Blackman and Vigna), top 53 bits as a double in [0, 1).
  const uint64_t result = rotl(state_[1] * 5, 7) * 9;
  const uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45);
  return static_cast<double>(result >> 11) * 0x1.0p-53;
}

double LinkModel::normal() {
  if (spare_normal_) {
    const double v = *spare_normal_;
    spare_normal_.reset();
    return v;
  }
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_normal_ = r * std::sin(2.0 * std::numbers::pi * u2);
  return r * std::cos(2.0 * std::numbers::pi * u2);
}

Verdict LinkModel::next() {
  Verdict verdict;
  verdict.keep_order = params_.keep_order;
  if (params_.burst_enter > 0.0) {
    const double u = uniform();
    bad_ = bad_ ? (u >= params_.burst_exit) : (u < params_.burst_enter);
  }
  if (bad_ && uniform() < params_.burst_loss) {
    verdict.drop = true;
    verdict.burst = true;
    return verdict;
  }
  if (params_.loss > 0.0 && uniform() < params_.loss) {
    verdict.drop = true;
    return verdict;
  }
  if (params_.latency_mean_s > 0.0 || params_.latency_jitter_s > 0.0) {
    const double jitter =
        params_.latency_jitter_s > 0.0 ? params_.latency_jitter_s * normal() : 0.0;
    verdict.delay_s = std::max(0.0, params_.latency_mean_s + jitter);
  }
  return verdict;
}

NetworkEmulator::NetworkEmulator(NetworkEmulation emulation, uint32_t self_index)
    : emulation_(std::move(emulation)), self_(self_index) {}

void NetworkEmulator::reset(NetworkEmulation emulation) {
  emulation_ = std::move(emulation);
  models_.clear();
}

LinkModel& NetworkEmulator::model(uint32_t sender, Channel channel) {
  const int rule = emulation_.ruleFor(sender, self_, now_s_);
  const uint64_t key = (static_cast<uint64_t>(rule + 1) << 33) | (uint64_t{sender} << 1) |
                       static_cast<uint64_t>(channel);
  auto it = models_.find(key);
  if (it == models_.end()) {
    // Each windowed rule its own stream; the defaults and a whole-run rule keep the link's stream.
    const LinkRule* r = rule < 0 ? nullptr : &emulation_.rules[static_cast<size_t>(rule)];
    const bool windowed = r != nullptr && (std::isfinite(r->from_s) || std::isfinite(r->until_s));
    const uint64_t seed =
        windowed ? emulation_.seed ^ (0x9E3779B97F4A7C15ull * static_cast<uint64_t>(rule + 1))
                 : emulation_.seed;
    it = models_
             .try_emplace(key, emulation_.paramsFor(sender, self_, now_s_), seed, sender, self_,
                          channel)
             .first;
  }
  return it->second;
}

Verdict NetworkEmulator::onDatagram(const std::optional<uint32_t>& sender, Channel channel) {
  ++counters_.total.received;
  LinkCounters* link = nullptr;
  if (sender) {
    link = &counters_.by_sender[*sender];
    ++link->received;
  } else {
    ++counters_.foreign;
  }
  if (!emulation_.enabled || (emulation_.from_clock_start && !clock_started_) ||
      (!sender && !emulation_.impair_foreign) ||
      (channel == Channel::kMetatraffic && !emulation_.impair_metatraffic)) {
    return {};
  }
  const Verdict verdict = model(sender.value_or(kAnyParticipant), channel).next();
  auto count = [&verdict](LinkCounters& c) {
    if (verdict.drop) {
      ++(verdict.burst ? c.dropped_burst : c.dropped_loss);
    } else if (verdict.delay_s > 0.0) {
      ++c.delayed;
      c.delay_sum_s += verdict.delay_s;
    }
  };
  count(counters_.total);
  if (link != nullptr) {
    count(*link);
  }
  return verdict;
}

}  // namespace flip::protocol
