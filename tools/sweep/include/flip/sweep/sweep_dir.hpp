// A sweep's output directory (docs/experiments.md): sweep.yaml (a copy of the file), plan.json
// (every run and its overrides: what --resume compares), records.jsonl (one line per finished
// run, appended and flushed as it ends), runs/<id>/ (flip_launch's run directories) with
// runs/<id>.log (its output). A run with a directory but no record was interrupted.
#pragma once

#include "flip/common/result.hpp"
#include "flip/scenario/sweep.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace flip::sweep {

enum class RunStatus {
  kOk,        // flip_launch exited 0: the flight completed and summary.json is there
  kFailed,    // a process crashed, failed to start, or the run wrote no summary
  kTimedOut,  // flip_launch's wall limit (exit 3) or the sweep's watchdog ended it
};
const char* toString(RunStatus status);

struct RunRecord {
  std::string id;
  RunStatus status = RunStatus::kFailed;
  int exit_code = -1;   // flip_launch's; -1 when a signal ended it
  double wall_s = 0.0;  // from its start to its end
  std::string reason;   // for kFailed / kTimedOut: what the sweep saw
};

// The plan of a sweep: every run's id, base and overrides in order, as plan.json holds it.
nlohmann::json planJson(const std::vector<scenario::SweepRun>& runs);

// A sweep directory's records.jsonl by run id, the last record of a run winning (a retried run).
// A line cut short by a crash mid-write, or without an id and a known status, is skipped; a
// missing file has no records.
std::map<std::string, RunRecord> readRecords(const std::filesystem::path& file);

class SweepDir {
 public:
  // A new sweep in `dir` (must not exist or be empty): writes sweep.yaml and plan.json.
  static Result<SweepDir> create(const std::filesystem::path& dir,
                                 const std::filesystem::path& sweep_file,
                                 const std::vector<scenario::SweepRun>& runs);
  // An existing sweep's directory: its plan.json must equal `runs`' plan (else an error naming
  // the first difference); its records are read back (the last record of a run wins).
  static Result<SweepDir> resume(const std::filesystem::path& dir,
                                 const std::vector<scenario::SweepRun>& runs);

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path runDir(const std::string& id) const { return dir_ / "runs" / id; }
  std::filesystem::path runLog(const std::string& id) const {
    return dir_ / "runs" / (id + ".log");
  }
  const std::map<std::string, RunRecord>& records() const { return records_; }

  // Makes runDir(id) free for a new flight: an interrupted (or retried) run's directory and log
  // are moved to runs/<id>.aborted/ (replacing an older one), so nothing of it is lost silently.
  Status clearRun(const std::string& id);
  // Appends the record (flushed) and keeps it.
  Status record(const RunRecord& record);

 private:
  explicit SweepDir(std::filesystem::path dir) : dir_(std::move(dir)) {}
  std::filesystem::path dir_;
  std::map<std::string, RunRecord> records_;
};

}  // namespace flip::sweep
