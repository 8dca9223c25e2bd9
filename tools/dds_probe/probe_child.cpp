// The probe's child: one participant publishing a trajectory at the given rate with a random
// phase and taking everyone else's; counts what was sent and received inside the window.
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "flip/transport/participant.hpp"
#include "probe.hpp"

namespace flip::tools {
namespace {

protocol::AgentTrajectory makeTrajectory(uint32_t agent, int pieces, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  planning::Coefficients c(6 * pieces, 3);
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    c.data()[i] = u(rng);
  }
  protocol::AgentTrajectory t;
  t.agent_id = agent;
  t.trajectory = planning::Trajectory(0.0, Eigen::VectorXd::Constant(pieces, 0.4), c);
  return t;
}

}  // namespace

int64_t wallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

int runProbeChild(const ProbeOptions& o) {
  const auto since_t0 = [&o](int64_t t) { return static_cast<double>(t - o.t0_ns) * 1e-9; };
  nlohmann::json report = {{"index", o.index}, {"started_s", since_t0(wallNowNs())}};
  auto write = [&](int code) {
    std::ofstream(o.out_file) << report.dump() << '\n';
    return code;
  };
  transport::ParticipantConfig c;
  c.domain_id = o.domain;
  c.participant_index = o.index;
  c.participant_count = o.procs;
  c.agent_count = o.procs;
  c.name = "flip_probe_" + std::to_string(o.index);
  c.profile_file = o.profile;
  if (o.loss > 0.0 || o.latency_ms > 0.0) {
    c.emulation.enabled = true;
    c.emulation.seed = 1;
    c.emulation.defaults.loss = o.loss;
    c.emulation.defaults.latency_mean_s = o.latency_ms * 1e-3;
    c.emulation.defaults.latency_jitter_s = o.jitter_ms * 1e-3;
  }
  o.dds.applyTo(c);
  auto participant = transport::Participant::create(c);
  if (!participant) {
    report["error"] = participant.error().message;
    return write(1);
  }
  report["created_s"] = since_t0(wallNowNs());
  auto writer = (*participant)->createWriter<protocol::AgentTrajectory>();
  auto reader = (*participant)->createReader<protocol::AgentTrajectory>();
  if (!writer || !reader) {
    report["error"] = !writer ? writer.error().message : reader.error().message;
    return write(1);
  }
  std::mt19937_64 rng(o.index + 1);
  protocol::AgentTrajectory msg = makeTrajectory(o.index, o.pieces, rng);
  const int64_t period_ns = static_cast<int64_t>(1e9 / o.rate_hz);
  int64_t next_pub = wallNowNs() + static_cast<int64_t>(rng() % static_cast<uint64_t>(period_ns));
  const int64_t stop = o.window_end_ns + 1'500'000'000;
  const uint32_t peers = o.procs - 1;
  int64_t matched_ns = 0;
  uint64_t tx = 0;
  uint64_t rx = 0;
  std::vector<float> latency_ms;
  std::vector<protocol::AgentTrajectory> got;
  std::vector<protocol::ReceiveInfo> infos;
  for (int64_t now = wallNowNs(); now < stop; now = wallNowNs()) {
    (*reader)->wait(std::chrono::nanoseconds(std::clamp<int64_t>(next_pub - now, 0, 100'000'000)));
    got.clear();
    infos.clear();
    (*reader)->take(got, &infos);  // own samples are skipped by the transport
    for (size_t i = 0; i < got.size(); ++i) {
      const int64_t stamp = got[i].wall_stamp_ns;
      if (stamp >= o.window_start_ns && stamp < o.window_end_ns) {
        ++rx;
        latency_ms.push_back(
            static_cast<float>(static_cast<double>(infos[i].receive_wall_ns - stamp) * 1e-6));
      }
    }
    now = wallNowNs();
    if (now >= next_pub) {
      ++msg.seq;
      msg.stamp = static_cast<double>(now - o.t0_ns) * 1e-9;
      msg.trajectory.setStartTime(msg.stamp);
      if ((*writer)->publish(msg).ok() && now >= o.window_start_ns && now < o.window_end_ns) {
        ++tx;
      }
      next_pub += period_ns;
    }
    if (matched_ns == 0 && (*reader)->matchedWriters() >= peers &&
        (*writer)->matchedReaders() >= peers) {
      matched_ns = now;
    }
  }
  const protocol::NetworkCounters net = (*participant)->networkCounters();
  report["matched_s"] = matched_ns > 0 ? since_t0(matched_ns) : -1.0;
  report["tx"] = tx;
  report["rx"] = rx;
  report["discovered"] = (*participant)->discoveredParticipants();
  report["matched_writers"] = (*reader)->matchedWriters();
  report["matched_readers"] = (*writer)->matchedReaders();
  report["datagrams"] = net.total.received;
  report["dropped"] = net.total.dropped();
  report["delayed"] = net.total.delayed;
  report["rejected"] = (*reader)->counts().rejected();
  report["latency_ms"] = latency_ms;
  return write(0);
}

}  // namespace flip::tools
