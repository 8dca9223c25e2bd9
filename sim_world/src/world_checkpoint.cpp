// world_state.json: the world's tracks, open contacts and numbering as JSON, and back.
#include "flip/sim_world/world_checkpoint.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace flip::sim_world {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json trajectoryJson(const planning::Trajectory& t) {
  if (t.empty()) return json();
  json d = json::array();
  for (Eigen::Index i = 0; i < t.durations().size(); ++i) d.push_back(t.durations()[i]);
  json c = json::array();
  for (Eigen::Index r = 0; r < t.coeffs().rows(); ++r) {
    for (int k = 0; k < 3; ++k) c.push_back(t.coeffs()(r, k));
  }
  return {{"start_time", t.startTime()}, {"durations", d}, {"coeffs", c}};
}

// Reads fields of one JSON object; the first problem is kept with its path.
class Fields {
 public:
  Fields(const json& j, std::string path, std::string& error)
      : j_(j), path_(std::move(path)), error_(error) {
    if (!j_.is_object()) fail("", "expected an object");
  }
  const json* at(const char* key) {
    if (!j_.is_object()) return nullptr;
    const auto it = j_.find(key);
    if (it == j_.end()) {
      fail(key, "missing");
      return nullptr;
    }
    return &*it;
  }
  double number(const char* key) {
    const json* v = at(key);
    if (v != nullptr && v->is_number()) return v->get<double>();
    if (v != nullptr) fail(key, "expected a number");
    return 0.0;
  }
  uint64_t count(const char* key) {
    const json* v = at(key);
    if (v != nullptr && v->is_number_unsigned()) return v->get<uint64_t>();
    if (v != nullptr) fail(key, "expected a non-negative integer");
    return 0;
  }
  bool flag(const char* key) {
    const json* v = at(key);
    if (v != nullptr && v->is_boolean()) return v->get<bool>();
    if (v != nullptr) fail(key, "expected true or false");
    return false;
  }
  Eigen::Vector3d vec3(const char* key) {
    const json* v = at(key);
    if (v != nullptr && v->is_array() && v->size() == 3 &&
        std::all_of(v->begin(), v->end(), [](const json& x) { return x.is_number(); })) {
      return {(*v)[0].get<double>(), (*v)[1].get<double>(), (*v)[2].get<double>()};
    }
    if (v != nullptr) fail(key, "expected [x, y, z]");
    return Eigen::Vector3d::Zero();
  }
  planning::Trajectory trajectory(const char* key) {
    const json* v = at(key);
    if (v == nullptr || v->is_null()) return {};
    Fields t(*v, path_ + "." + key, error_);
    const json* d = t.at("durations");
    const json* c = t.at("coeffs");
    const double start = t.number("start_time");
    if (d == nullptr || c == nullptr || !d->is_array() || !c->is_array() ||
        d->size() > static_cast<size_t>(planning::Trajectory::kMaxPieces) ||
        c->size() != 18 * d->size()) {
      fail(key, "expected durations (at most 64) and 18 coefficients per piece");
      return {};
    }
    Eigen::VectorXd durations(static_cast<Eigen::Index>(d->size()));
    planning::Coefficients coeffs(static_cast<Eigen::Index>(6 * d->size()), 3);
    for (size_t i = 0; i < d->size(); ++i) {
      durations[static_cast<Eigen::Index>(i)] = (*d)[i].is_number() ? (*d)[i].get<double>() : NAN;
    }
    for (size_t i = 0; i < c->size(); ++i) {
      coeffs(static_cast<Eigen::Index>(i / 3), static_cast<int>(i % 3)) =
          (*c)[i].is_number() ? (*c)[i].get<double>() : NAN;
    }
    planning::Trajectory out(start, std::move(durations), std::move(coeffs));
    if (out.check() != planning::TrajectoryCheck::kOk) {
      fail(key, "not a valid trajectory");
      return {};
    }
    return out;
  }
  void fail(const std::string& key, const std::string& why) {
    if (error_.empty()) error_ = path_ + (key.empty() ? "" : "." + key) + ": " + why;
  }

 private:
  const json& j_;
  std::string path_;
  std::string& error_;
};

json trackJson(const AgentTrack& t) {
  json j;
  j["start"] = vec(t.start);
  j["current"] = trajectoryJson(t.current);
  j["pending"] = trajectoryJson(t.pending);
  j["heard"] = t.heard;
  j["seq"] = t.seq;
  j["source"] = t.source;
  j["stamp"] = t.stamp;
  j["status"] = t.status;
  j["neighbours"] = t.neighbours;
  j["last_heard_s"] = t.last_heard_s;
  j["liveness"] = static_cast<int>(t.liveness);
  j["crashed"] = t.crashed;
  j["absent"] = t.absent;
  j["joins_late"] = t.joins_late;
  j["dead_source"] = t.dead_source ? json(*t.dead_source) : json();
  j["hold"] = vec(t.hold);
  j["hovering"] = t.hovering;
  j["falling"] = t.falling;
  j["fall_start_s"] = t.fall_start_s;
  j["landed"] = t.landed;
  return j;
}

AgentTrack trackFromJson(const json& j, const std::string& path, std::string& error) {
  Fields f(j, path, error);
  AgentTrack t;
  t.start = f.vec3("start");
  t.current = f.trajectory("current");
  t.pending = f.trajectory("pending");
  t.heard = f.flag("heard");
  t.seq = static_cast<uint32_t>(f.count("seq"));
  t.source = static_cast<uint32_t>(f.count("source"));
  t.stamp = f.number("stamp");
  t.status = static_cast<uint8_t>(f.count("status"));
  t.neighbours = static_cast<uint32_t>(f.count("neighbours"));
  t.last_heard_s = f.number("last_heard_s");
  const uint64_t liveness = f.count("liveness");
  if (liveness > static_cast<uint64_t>(Liveness::kDown)) f.fail("liveness", "expected 0, 1 or 2");
  t.liveness = static_cast<Liveness>(liveness);
  t.crashed = f.flag("crashed");
  t.absent = f.flag("absent");
  t.joins_late = f.flag("joins_late");
  if (const json* d = f.at("dead_source"); d != nullptr && !d->is_null()) {
    t.dead_source = static_cast<uint32_t>(f.count("dead_source"));
  }
  t.hold = f.vec3("hold");
  t.hovering = f.flag("hovering");
  t.falling = f.flag("falling");
  t.fall_start_s = f.number("fall_start_s");
  t.landed = f.flag("landed");
  return t;
}

}  // namespace

std::string toJson(const WorldCheckpoint& c) {
  json j;
  j["tick"] = c.sim.tick;
  j["sim_time"] = c.sim_time;
  j["wall_s"] = c.wall_s;
  j["real_time_factor"] = c.real_time_factor;
  j["event_seq"] = c.event_seq;
  j["command_seq"] = c.command_seq;
  j["clock_tick"] = c.clock_tick;
  json tracks = json::array();
  for (const AgentTrack& t : c.sim.tracks) tracks.push_back(trackJson(t));
  j["tracks"] = std::move(tracks);
  json open = json::array();
  for (const OpenContact& o : c.sim.open_contacts) {
    open.push_back({{"kind", static_cast<int>(o.kind)},
                    {"agent", o.agent},
                    {"other", o.other},
                    {"start_s", o.start_s},
                    {"deepest_m", o.deepest_m},
                    {"position", vec(o.position)}});
  }
  j["open_contacts"] = std::move(open);
  j["collisions_obstacle"] = c.sim.collision_counts.obstacle;
  j["collisions_agent"] = c.sim.collision_counts.agent;
  return j.dump() + "\n";
}

Result<WorldCheckpoint> checkpointFromJson(std::string_view text, size_t agents,
                                           const std::string& source) {
  const json j = json::parse(text, nullptr, false);
  std::string error;
  Fields f(j, source, error);
  WorldCheckpoint c;
  c.sim.tick = f.count("tick");
  c.sim_time = f.number("sim_time");
  c.wall_s = f.number("wall_s");
  c.real_time_factor = f.number("real_time_factor");
  c.event_seq = static_cast<uint32_t>(f.count("event_seq"));
  c.command_seq = static_cast<uint32_t>(f.count("command_seq"));
  c.clock_tick = f.count("clock_tick");
  c.sim.collision_counts.obstacle = f.count("collisions_obstacle");
  c.sim.collision_counts.agent = f.count("collisions_agent");
  if (const json* tracks = f.at("tracks"); tracks != nullptr) {
    if (!tracks->is_array() || tracks->size() != agents) {
      f.fail("tracks", "expected one track per agent (" + std::to_string(agents) + ")");
    } else {
      for (size_t i = 0; i < tracks->size(); ++i) {
        c.sim.tracks.push_back(
            trackFromJson((*tracks)[i], source + ".tracks[" + std::to_string(i) + "]", error));
      }
    }
  }
  if (const json* open = f.at("open_contacts"); open != nullptr && open->is_array()) {
    for (size_t i = 0; i < open->size(); ++i) {
      Fields o((*open)[i], source + ".open_contacts[" + std::to_string(i) + "]", error);
      OpenContact contact;
      const uint64_t kind = o.count("kind");
      contact.kind = kind == static_cast<uint64_t>(protocol::EventKind::kCollisionAgent)
                         ? protocol::EventKind::kCollisionAgent
                         : protocol::EventKind::kCollisionObstacle;
      contact.agent = static_cast<uint32_t>(o.count("agent"));
      contact.other = static_cast<uint32_t>(o.count("other"));
      contact.start_s = o.number("start_s");
      contact.deepest_m = o.number("deepest_m");
      contact.position = o.vec3("position");
      if (contact.agent >= agents) o.fail("agent", "no such agent");
      c.sim.open_contacts.push_back(contact);
    }
  } else if (open != nullptr) {
    f.fail("open_contacts", "expected a list");
  }
  if (!error.empty()) return Error{error};
  if (!std::isfinite(c.sim_time) || !std::isfinite(c.wall_s) || !(c.real_time_factor > 0.0)) {
    return Error{source + ": sim_time, wall_s and real_time_factor must be finite (rate > 0)"};
  }
  return c;
}

uint64_t resumeTick(const WorldCheckpoint& checkpoint, double wall_s, double tick_hz) {
  const double away = std::max(0.0, wall_s - checkpoint.wall_s);
  const double sim = checkpoint.sim_time + checkpoint.real_time_factor * away;
  const auto tick = static_cast<uint64_t>(std::ceil(sim * tick_hz - 1e-6));
  return std::max(tick, checkpoint.sim.tick + 1);
}

}  // namespace flip::sim_world
