// results.csv and results.md from the runs, their records and their summaries.
#include "flip/sweep/results.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace flip::sweep {

namespace {

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string jsonCell(const nlohmann::json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", value.get<double>());
    return text;
  }
  return value.dump();
}

std::string number(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::string meanSd(const Spread& s, int decimals) {
  if (s.n == 0) return "-";
  return number(s.mean, decimals) + " ± " + number(s.sd, decimals);
}

// A summary number, or nothing when it is missing or null.
std::optional<double> field(const nlohmann::json& summary, const char* key) {
  if (!summary.contains(key) || !summary[key].is_number()) return std::nullopt;
  return summary[key].get<double>();
}

}  // namespace

Spread spreadOf(const std::vector<double>& values) {
  Spread s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) {
    s.mean = s.sd = std::nan("");
    return s;
  }
  for (double v : values) s.mean += v;
  s.mean /= s.n;
  if (s.n > 1) {
    double sq = 0.0;
    for (double v : values) sq += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(sq / (s.n - 1));
  }
  return s;
}

std::string resultsCsv(const std::vector<RunResult>& results) {
  std::vector<std::string> setting_keys;
  std::set<std::string> seen_settings;
  std::vector<std::string> summary_keys;
  std::set<std::string> seen_summary;
  for (const RunResult& r : results) {
    for (const scenario::SweepSetting& s : r.run->settings) {
      if (seen_settings.insert(s.key).second) setting_keys.push_back(s.key);
    }
    if (r.summary && r.summary->is_object()) {
      for (const auto& [key, value] : r.summary->items()) {
        if (seen_summary.insert(key).second) summary_keys.push_back(key);
      }
    }
  }
  std::ostringstream out;
  out << "id,cell,label,base,seed,status,exit_code,wall_s,reason";
  for (const std::string& k : setting_keys) out << ',' << csvField(k);
  for (const std::string& k : summary_keys) out << ',' << csvField(k);
  out << '\n';
  for (const RunResult& r : results) {
    out << csvField(r.run->id) << ',' << r.run->cell << ',' << csvField(r.run->label) << ','
        << csvField(r.run->base_label) << ',' << r.run->seed << ',';
    if (r.record != nullptr) {
      out << toString(r.record->status) << ',' << r.record->exit_code << ','
          << number(r.record->wall_s, 1) << ',' << csvField(r.record->reason);
    } else {
      out << "not_run,,,";
    }
    for (const std::string& k : setting_keys) {
      out << ',';
      for (const scenario::SweepSetting& s : r.run->settings) {
        if (s.key == k) out << csvField(s.value);
      }
    }
    for (const std::string& k : summary_keys) {
      out << ',';
      if (r.summary && r.summary->is_object() && r.summary->contains(k)) {
        out << csvField(jsonCell((*r.summary)[k]));
      }
    }
    out << '\n';
  }
  return out.str();
}

std::string resultsMarkdown(const ReportHeader& h, const std::vector<RunResult>& results) {
  std::ostringstream out;
  out << "# Sweep " << h.name << "\n\n";
  out << "- sweep file: `" << h.sweep_file << "`\n";
  out << "- command: `" << h.command << "`\n";
  out << "- machine: " << h.machine << "\n";
  out << "- started: " << h.started << "; " << h.done << " of " << h.total << " runs done in "
      << number(h.wall_s / 60.0, 1) << " min of wall time\n\n";
  out << "Per cell, mean ± standard deviation over the runs that completed (`ok`): the fraction "
         "of normal agents at their goal, collisions (obstacle + agent starts), e_dist over the "
         "normal agents (m), planning time (ms), messages dropped (emulated losses and rejected "
         "samples, all processes), the real-time factor the flight kept and the wall time of one "
         "run (s). Every run's numbers are in "
         "results.csv.\n\n";
  out << "| cell | settings | ok | goal reached | collisions | e_dist normal | t_plan ms | "
         "dropped | rtf | wall s |\n";
  out << "|---:|---|---:|---|---|---|---|---|---|---|\n";
  std::size_t i = 0;
  while (i < results.size()) {
    const int cell = results[i].run->cell;
    std::vector<double> goal, collisions, e_dist, t_plan, dropped, rtf, wall;
    int ok = 0;
    int runs = 0;
    int failed = 0;
    int unflown = 0;
    const std::string label = results[i].run->label;
    for (; i < results.size() && results[i].run->cell == cell; ++i) {
      const RunResult& r = results[i];
      ++runs;
      if (r.record == nullptr) {
        ++unflown;
        continue;
      }
      if (r.record->status != RunStatus::kOk || !r.summary) {
        ++failed;
        continue;
      }
      ++ok;
      const nlohmann::json& s = *r.summary;
      const auto reached = field(s, "agents_reached_goal");
      const auto normal = field(s, "normal_agents");
      if (reached && normal && *normal > 0) goal.push_back(*reached / *normal);
      const auto obstacle = field(s, "collisions_obstacle");
      const auto agent = field(s, "collisions_agent");
      if (obstacle && agent) collisions.push_back(*obstacle + *agent);
      if (const auto v = field(s, "e_dist_normal_mean")) e_dist.push_back(*v);
      if (const auto v = field(s, "t_plan_mean_ms")) t_plan.push_back(*v);
      if (const auto v = field(s, "messages_dropped")) dropped.push_back(*v);
      if (const auto v = field(s, "real_time_factor")) rtf.push_back(*v);
      wall.push_back(r.record->wall_s);
    }
    std::string notes;
    if (failed > 0) notes += ", " + std::to_string(failed) + " failed";
    if (unflown > 0) notes += ", " + std::to_string(unflown) + " not flown";
    out << "| " << cell << " | " << label << " | " << ok << "/" << runs
        << (notes.empty() ? "" : " (" + notes.substr(2) + ")") << " | " << meanSd(spreadOf(goal), 2)
        << " | " << meanSd(spreadOf(collisions), 1) << " | " << meanSd(spreadOf(e_dist), 3) << " | "
        << meanSd(spreadOf(t_plan), 2) << " | " << meanSd(spreadOf(dropped), 0) << " | "
        << meanSd(spreadOf(rtf), 2) << " | " << meanSd(spreadOf(wall), 1) << " |\n";
  }
  return out.str();
}

}  // namespace flip::sweep
