#include "flip/report/report_command.hpp"

#include "flip/report/browser.hpp"
#include "flip/report/figures.hpp"
#include "flip/report/page_writer.hpp"
#include "flip/report/run_page.hpp"
#include "flip/report/sweep_page.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <ostream>
#include <set>

namespace flip::report {

namespace fs = std::filesystem;

namespace {

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", &tm);
  return text;
}

enum class InputKind { kRun, kSweep };

struct Input {
  fs::path dir;
  InputKind kind = InputKind::kRun;
  std::string name;  // unique among the inputs
};

Result<std::vector<Input>> classifyInputs(const std::vector<fs::path>& dirs) {
  std::vector<Input> inputs;
  std::string problems;
  std::set<std::string> names;
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      problems += "\n  " + dir.string() + ": not a directory";
      continue;
    }
    Input in{dir, InputKind::kRun, {}};
    if (isSweepDir(dir)) {
      in.kind = InputKind::kSweep;
    } else if (!isRunDir(dir)) {
      problems += "\n  " + dir.string() +
                  ": neither a run directory (summary.json, metrics.csv) nor a sweep directory "
                  "(plan.json)";
      continue;
    }
    const std::string base = fs::absolute(dir).lexically_normal().filename().string();
    in.name = base.empty() ? "input" : base;
    for (int k = 2; !names.insert(in.name).second; ++k) in.name = base + "-" + std::to_string(k);
    inputs.push_back(std::move(in));
  }
  if (!problems.empty()) return Error{"flip_report: bad input:" + problems};
  return inputs;
}

struct Writer {
  const ReportOptions& options;
  const fs::path& out;
  std::ostream& log;
  std::ostream& err;
  std::string generated = utcNow();
  int pages = 0;
  int failures = 0;

  void warnAll(const std::string& what, const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings) err << "flip_report: " << what << ": " << w << '\n';
  }

  // A page that could not be made: said, counted, and no entry for an overview.
  nlohmann::json failed(const Error& error) {
    err << "flip_report: " << error.message << '\n';
    ++failures;
    return nullptr;
  }

  // One run's page at `page`; its headline for an overview, or null when it failed.
  nlohmann::json run(const fs::path& dir, const std::string& page, const std::string& up) {
    RunPageOptions o;
    o.replay = options.replay;
    o.up_href = up;
    o.generated_utc = generated;
    auto built = buildRunPage(dir, o);
    if (!built) return failed(built.error());
    warnAll(dir.string(), built->warnings);
    if (Status s = writePage(out, page, built->title + " - " + built->id, built->data); !s) {
      return failed(s.error());
    }
    ++pages;
    return {{"title", built->title}, {"summary", headline(built->data["summary"])}};
  }

  // A sweep's page at `page` (folder/index.html) and its runs' pages in folder/runs/.
  nlohmann::json sweep(const fs::path& dir, const std::string& page, const std::string& up) {
    const std::string folder = fs::path(page).parent_path().string();
    const std::string prefix = folder.empty() ? "" : folder + "/";
    SweepPageOptions o;
    o.up_href = up;
    o.generated_utc = generated;
    o.run_href = [](const std::string& id) { return "runs/" + id + ".html"; };
    auto built = buildSweepPage(dir, o);
    if (!built) return failed(built.error());
    warnAll(dir.string(), built->warnings);
    for (const SweepRunEntry& r : built->runs) {
      if (r.has_run_dir) run(r.dir, prefix + "runs/" + r.id + ".html", "../index.html");
    }
    if (Status s = writePage(out, page, "sweep " + built->title, built->data); !s) {
      return failed(s.error());
    }
    ++pages;
    return {{"title", built->title}, {"summary", {{"runs", built->runs.size()}}}};
  }
};

std::uintmax_t directoryBytes(const fs::path& dir) {
  std::uintmax_t total = 0;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  }
  return total;
}

int renderPngs(const ReportOptions& options, const fs::path& out,
               const std::vector<std::pair<std::string, std::string>>& pages, std::ostream& log,
               std::ostream& err) {
  BrowserOptions b;
  b.executable = options.chromium;
  b.width = 1200;
  b.device_scale = 2.0;  // print resolution
  b.timeout_s = options.timeout_s;
  auto browser = Browser::launch(b);
  if (!browser) {
    err << "flip_report: --png: " << browser.error().message << '\n';
    return 1;
  }
  int failures = 0;
  for (const auto& [page, prefix] : pages) {
    auto files = renderFigures(*browser, out / page, out / "figures", prefix, options.timeout_s);
    if (!files) {
      err << "flip_report: --png: " << files.error().message << '\n';
      ++failures;
      continue;
    }
    log << "figures: " << files->size() << " from " << page << " in " << (out / "figures").string()
        << '\n';
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

int runReportCommand(const ReportOptions& options, std::ostream& out, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  auto inputs = classifyInputs(options.inputs);
  if (!inputs) {
    err << inputs.error().message << '\n';
    return 2;
  }
  const fs::path dir = options.out ? *options.out : options.inputs.front() / "report";
  for (const Input& in : *inputs) {
    std::error_code ec;
    if (fs::equivalent(in.dir, dir, ec)) {
      err << "flip_report: --out " << dir.string()
          << ": that is an input directory; the report goes into a directory of its own\n";
      return 2;
    }
  }
  if (Status s = writeAssets(options.assets, dir); !s) {
    err << "flip_report: " << s.error().message << '\n';
    return 1;
  }
  Writer writer{options, dir, out, err};
  std::vector<std::pair<std::string, std::string>> figure_pages;  // page, figure file prefix
  if (inputs->size() == 1) {
    const Input& in = inputs->front();
    if (in.kind == InputKind::kRun) {
      writer.run(in.dir, "index.html", "");
    } else {
      writer.sweep(in.dir, "index.html", "");
    }
    figure_pages.emplace_back("index.html", in.name + "-");
  } else {
    nlohmann::json entries = nlohmann::json::array();
    for (const Input& in : *inputs) {
      const bool run = in.kind == InputKind::kRun;
      const std::string page =
          run ? "runs/" + in.name + ".html" : "sweeps/" + in.name + "/index.html";
      nlohmann::json entry = run ? writer.run(in.dir, page, "../index.html")
                                 : writer.sweep(in.dir, page, "../../index.html");
      if (entry.is_null()) continue;
      entry["kind"] = run ? "run" : "sweep";
      entry["path"] = fs::absolute(in.dir).lexically_normal().string();
      entry["href"] = page;
      entries.push_back(std::move(entry));
      figure_pages.emplace_back(page, in.name + "-");
    }
    const nlohmann::json index = {{"kind", "index"},
                                  {"schema", 1},
                                  {"title", "FLIP report"},
                                  {"generated_utc", writer.generated},
                                  {"entries", entries}};
    if (Status s = writePage(dir, "index.html", "FLIP report", index); !s) {
      err << "flip_report: " << s.error().message << '\n';
      return 1;
    }
    ++writer.pages;
  }
  int status = writer.failures == 0 ? 0 : 1;
  if (options.png && renderPngs(options, dir, figure_pages, out, err) != 0) status = 1;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char numbers[64];
  std::snprintf(numbers, sizeof numbers, "%.1f MiB, %.1f s",
                static_cast<double>(directoryBytes(dir)) / (1 << 20), wall);
  out << "report: " << (dir / "index.html").string() << " (" << writer.pages << " pages, "
      << numbers << ")\n";
  return status;
}

}  // namespace flip::report
