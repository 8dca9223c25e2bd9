// flip_sweep: check the sweep, open its directory, fly the missing runs, write the results.
#include "flip/sweep/sweep_command.hpp"

#include "flip/common/own_executable.hpp"
#include "flip/launch/run_files.hpp"
#include "flip/scenario/sweep.hpp"
#include "flip/sweep/results.hpp"
#include "flip/sweep/sweep_check.hpp"
#include "flip/sweep/sweep_runner.hpp"

#include <unistd.h>

#include <ctime>
#include <fstream>
#include <map>
#include <regex>
#include <thread>

namespace flip::sweep {

namespace fs = std::filesystem;

namespace {

// sweeps/<name>-<stamp>, with -2, -3, ... when taken.
fs::path defaultOut(const std::string& name) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  const fs::path base = fs::path("sweeps") / (name + "-" + stamp);
  fs::path dir = base;
  std::error_code ec;
  for (int k = 2; fs::exists(dir, ec); ++k) dir = base.string() + "-" + std::to_string(k);
  return dir;
}

fs::path besideSelf(const std::string& name) {
  const fs::path self = ownExecutable();
  return self.empty() ? fs::path(name) : self.parent_path() / name;
}

std::string firstLineWith(const char* file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) == 0) {
      const std::size_t colon = line.find(':');
      std::string value = colon == std::string::npos ? line : line.substr(colon + 1);
      value.erase(0, value.find_first_not_of(" \t"));
      return value;
    }
  }
  return "?";
}

// "2 cores, <CPU model>, 24 GiB; load average 0.52 at the start".
std::string machine() {
  std::string memory = firstLineWith("/proc/meminfo", "MemTotal");
  try {
    memory = std::to_string(std::stoll(memory) / (1024 * 1024)) + " GiB";
  } catch (const std::exception&) {
  }
  std::ifstream loadavg("/proc/loadavg");
  std::string load = "?";
  loadavg >> load;
  return std::to_string(std::thread::hardware_concurrency()) + " cores, " +
         firstLineWith("/proc/cpuinfo", "model name") + ", " + memory + "; load average " + load +
         " at the start";
}

std::string localTime() {
  char text[40];
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S %Z", &local);
  return text;
}

class ResultFiles {
 public:
  ResultFiles(const SweepDir& dir, const std::vector<scenario::SweepRun>& runs, ReportHeader header)
      : dir_(dir), runs_(runs), header_(std::move(header)), started_(std::time(nullptr)) {}

  void write() {
    std::vector<RunResult> results;
    int done = 0;
    for (const scenario::SweepRun& run : runs_) {
      RunResult r{&run, nullptr, std::nullopt};
      if (const auto it = dir_.records().find(run.id); it != dir_.records().end()) {
        r.record = &it->second;
        ++done;
        auto cached = summaries_.find(run.id);
        if (cached == summaries_.end() || cached->second.first != it->second.wall_s) {
          cached = summaries_
                       .insert_or_assign(
                           run.id,
                           std::make_pair(it->second.wall_s,
                                          launch::readJson(dir_.runDir(run.id) / "summary.json")))
                       .first;
        }
        r.summary = cached->second.second;
      }
      results.push_back(std::move(r));
    }
    header_.done = done;
    header_.total = static_cast<int>(runs_.size());
    header_.wall_s = static_cast<double>(std::time(nullptr) - started_) + previous_wall_s_;
    launch::writeFileAtomically(dir_.dir() / "results.csv", resultsCsv(results));
    launch::writeFileAtomically(dir_.dir() / "results.md", resultsMarkdown(header_, results));
  }
  // Wall time the sweep spent before this invocation (the records of a resumed sweep).
  void addPreviousWall(double s) { previous_wall_s_ += s; }

 private:
  const SweepDir& dir_;
  const std::vector<scenario::SweepRun>& runs_;
  ReportHeader header_;
  std::time_t started_;
  double previous_wall_s_ = 0.0;
  std::map<std::string, std::pair<double, std::optional<nlohmann::json>>> summaries_;
};

}  // namespace

int runSweepCommand(const SweepOptions& o, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  const fs::path root = o.project_root.empty() ? fs::current_path(ec) : o.project_root;
  const Result<scenario::SweepSpec> spec = scenario::loadSweep(o.sweep_file, root);
  if (!spec) {
    err << spec.error().message << "\n";
    return 2;
  }
  std::vector<scenario::SweepRun> runs = scenario::expandSweep(*spec);
  if (const Status checked = checkRuns(runs, o.sweep_file.string()); !checked) {
    err << checked.error().message << "\n";
    return 2;
  }
  if (o.check) {
    out << o.sweep_file.string() << ": " << runs.size() << " runs (" << spec->bases.size()
        << " base(s) x cells x " << spec->seeds.size() << " seed(s)), every scenario valid\n";
    return 0;
  }
  std::optional<std::regex> only;
  if (!o.only.empty()) {
    try {
      only = std::regex(o.only, std::regex::extended);
    } catch (const std::regex_error& e) {
      err << "flip_sweep: --only '" << o.only << "': not a regular expression (" << e.what()
          << ")\n";
      return 2;
    }
  }
  Result<SweepDir> dir =
      o.resume ? SweepDir::resume(*o.out, runs)
               : SweepDir::create(o.out.value_or(defaultOut(spec->name)), o.sweep_file, runs);
  if (!dir) {
    err << dir.error().message << "\n";
    return 2;
  }
  ReportHeader header;
  header.name = spec->name;
  header.sweep_file = o.sweep_file.string();
  header.command = o.command_line;
  header.machine = machine();
  header.started = localTime();
  ResultFiles files(*dir, runs, header);
  for (const auto& [id, record] : dir->records())
    files.addPreviousWall(record.wall_s / o.jobs.value_or(spec->jobs));

  RunnerParams params;
  params.only = only;
  params.launch_bin = o.launch_bin.empty() ? besideSelf("flip_launch") : o.launch_bin;
  params.jobs = o.jobs.value_or(spec->jobs);
  params.timeout_s = o.timeout_s ? o.timeout_s : spec->timeout_s;
  params.retry_failed = o.retry_failed;
  params.tty = isatty(STDOUT_FILENO) == 1;
  params.after_each = [&files] { files.write(); };
  out << "flip sweep " << spec->name << ": directory " << dir->dir().string() << "\n";
  const RunnerReport report = runSweep(*dir, runs, params, out);
  files.write();
  out << (params.tty ? "\n" : "") << "sweep " << spec->name << ": " << report.flown
      << " flown now, " << dir->records().size() << " of " << runs.size() << " recorded, "
      << report.failed << " failed or timed out, " << report.remaining << " selected still to fly; "
      << (dir->dir() / "results.md").string() << "\n";
  if (report.signal != 0) return 128 + report.signal;
  return report.failed > 0 || report.remaining > 0 ? 1 : 0;
}

}  // namespace flip::sweep
