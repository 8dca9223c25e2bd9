// The sweep directory: creation, the plan comparison of --resume, run records.
#include "flip/sweep/sweep_dir.hpp"

#include "flip/launch/run_files.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

namespace flip::sweep {

namespace fs = std::filesystem;

namespace {

constexpr const char* kRecords = "records.jsonl";
constexpr const char* kPlan = "plan.json";

std::optional<RunStatus> statusFromString(const std::string& name) {
  for (RunStatus s : {RunStatus::kOk, RunStatus::kFailed, RunStatus::kTimedOut}) {
    if (name == toString(s)) return s;
  }
  return std::nullopt;
}

// "run 3 (003-loss=0.3-s1): overrides differ" for the first place where two plans differ.
std::string firstDifference(const nlohmann::json& had, const nlohmann::json& wants) {
  const std::size_t n = std::min(had.size(), wants.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (had[i] != wants[i]) {
      return "run " + std::to_string(i) + " was " + had[i].value("id", std::string("?")) +
             " and is now " + wants[i].value("id", std::string("?")) +
             (had[i].value("id", std::string()) == wants[i].value("id", std::string())
                  ? " with other settings"
                  : "");
    }
  }
  return "it had " + std::to_string(had.size()) + " runs and now has " +
         std::to_string(wants.size());
}

}  // namespace

const char* toString(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kTimedOut:
      return "timed_out";
  }
  return "failed";
}

nlohmann::json planJson(const std::vector<scenario::SweepRun>& runs) {
  nlohmann::json plan = nlohmann::json::array();
  for (const scenario::SweepRun& run : runs) {
    nlohmann::json sets = nlohmann::json::array();
    for (const scenario::Override& o : run.overrides()) sets.push_back(o.path + "=" + o.value);
    plan.push_back({{"id", run.id},
                    {"cell", run.cell},
                    {"label", run.label},
                    {"base", run.base.string()},
                    {"seed", run.seed},
                    {"set", sets}});
  }
  return plan;
}

Result<SweepDir> SweepDir::create(const fs::path& dir, const fs::path& sweep_file,
                                  const std::vector<scenario::SweepRun>& runs) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) {
    return Error{"flip_sweep: --out " + dir.string() +
                 ": exists and is not an empty directory (--resume continues a sweep there)"};
  }
  fs::create_directories(dir / "runs", ec);
  if (ec) return Error{"flip_sweep: cannot create " + dir.string() + ": " + ec.message()};
  SweepDir out(fs::absolute(dir));
  std::ifstream in(sweep_file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (Status s = launch::writeFileAtomically(out.dir_ / "sweep.yaml", text.str()); !s)
    return s.error();
  if (Status s = launch::writeFileAtomically(out.dir_ / kPlan, planJson(runs).dump(2) + "\n"); !s) {
    return s.error();
  }
  return out;
}

Result<SweepDir> SweepDir::resume(const fs::path& dir,
                                  const std::vector<scenario::SweepRun>& runs) {
  const std::optional<nlohmann::json> had = launch::readJson(dir / kPlan);
  if (!had || !had->is_array()) {
    return Error{"flip_sweep: --resume: " + (dir / kPlan).string() +
                 " is missing or unreadable: not a sweep directory"};
  }
  const nlohmann::json wants = planJson(runs);
  if (*had != wants) {
    return Error{"flip_sweep: --resume: " + dir.string() + " holds another sweep (" +
                 firstDifference(*had, wants) + "); use a new --out for a changed sweep file"};
  }
  SweepDir out(fs::absolute(dir));
  std::error_code ec;
  fs::create_directories(out.dir_ / "runs", ec);
  out.records_ = readRecords(out.dir_ / kRecords);  // a run with a cut-short record runs again
  return out;
}

std::map<std::string, RunRecord> readRecords(const fs::path& file) {
  std::map<std::string, RunRecord> records;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("id") || !j["id"].is_string()) continue;
    const auto status = statusFromString(j.value("status", std::string()));
    if (!status) continue;
    RunRecord r;
    r.id = j["id"].get<std::string>();
    r.status = *status;
    r.exit_code = j.value("exit_code", -1);
    r.wall_s = j.value("wall_s", 0.0);
    r.reason = j.value("reason", std::string());
    records[r.id] = r;
  }
  return records;
}

Status SweepDir::clearRun(const std::string& id) {
  std::error_code ec;
  const fs::path run = runDir(id);
  const fs::path log = runLog(id);
  if (!fs::exists(run, ec) && !fs::exists(log, ec)) return {};
  const fs::path aside = dir_ / "runs" / (id + ".aborted");
  fs::remove_all(aside, ec);
  fs::create_directories(aside, ec);
  if (fs::exists(run, ec)) fs::rename(run, aside / "run", ec);
  if (!ec && fs::exists(log, ec)) fs::rename(log, aside / "launch.log", ec);
  if (ec) return Error{"flip_sweep: cannot move " + run.string() + " aside: " + ec.message()};
  records_.erase(id);
  return {};
}

Status SweepDir::record(const RunRecord& r) {
  nlohmann::json j = {{"id", r.id},
                      {"status", toString(r.status)},
                      {"exit_code", r.exit_code},
                      {"wall_s", r.wall_s},
                      {"reason", r.reason}};
  std::ofstream out(dir_ / kRecords, std::ios::app);
  out << j.dump() << "\n";
  out.flush();
  if (!out) return Error{"flip_sweep: cannot append to " + (dir_ / kRecords).string()};
  records_[r.id] = r;
  return {};
}

}  // namespace flip::sweep
