#!/usr/bin/env bash
# bench_scale.sh: flies a scenario (default scenarios/smoke20.yaml) with flip_launch at several
# swarm sizes and measures time to ready, achieved real-time factor, CPU, agent RSS and quality.
# One JSON line per size, then a table; `./flip bench scale` runs it (docs/benchmarks.md).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${FLIP_BUILD_DIR:-$ROOT/build}"

usage() {
  cat <<'USAGE'
usage: ./flip bench scale [--agents "20 60 120"] [--rtf R] [--tick-hz H] [--out DIR]
                          [--scenario FILE] [--set key=value ...] [--timeout S] [--build-dir DIR]

  --agents LIST   swarm sizes, flown one after the other (default "20 60 120")
  --rtf R         world.clock.real_time_factor for every size (default: per size, below)
  --tick-hz H     world.clock.tick_hz for every size (default: per size, below)
  --out DIR       results directory, new or empty (default runs/bench-scale-<time>): per size N
                  the run directory nN/ and the launcher's output nN.launch.log; results.jsonl
  --scenario F    base scenario (default scenarios/smoke20.yaml); each size sets agents.count
  --set k=v       extra override for every run (repeatable), applied after the script's own
  --timeout S     wall seconds a run may take, discovery included (default 420)
  --build-dir D   build directory of flip_launch and the processes ($FLIP_BUILD_DIR, or build)

Per-size defaults (chosen by measurement, docs/benchmarks.md "Runtime scale"):
  real_time_factor 1.0 for N <= 20, 0.5 above;  tick_hz 50 for N <= 60, 25 above.
Samples /proc while each run flies: utime+stime of every process in RUN/processes.json, agents'
VmRSS (mid-flight snapshot and peak), /proc/stat busy share. Never signals anything but the
launcher it started, and that only (SIGTERM) when a run overruns --timeout by 30 s.
USAGE
}

agents_list="20 60 120"
rtf_all=""
tick_all=""
out_dir=""
scenario="$ROOT/scenarios/smoke20.yaml"
timeout_s=420
extra_sets=()
while (($# > 0)); do
  case "$1" in
    --agents) agents_list="$2"; shift 2 ;;
    --rtf) rtf_all="$2"; shift 2 ;;
    --tick-hz) tick_all="$2"; shift 2 ;;
    --out) out_dir="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --set) extra_sets+=(--set "$2"); shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --build-dir) BUILD_DIR="$2"; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "bench_scale: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

launcher="$BUILD_DIR/tools/flip_launch"
for exe in "$launcher" "$BUILD_DIR/sim_world/flip_world" "$BUILD_DIR/tools/flip_recorder" \
  "$BUILD_DIR/agent/flip_agent"; do
  [[ -x "$exe" ]] || { echo "bench_scale: $exe was not built" >&2; exit 1; }
done
command -v python3 >/dev/null || { echo "bench_scale: python3 is needed" >&2; exit 1; }
[[ -n "$out_dir" ]] || out_dir="$PWD/runs/bench-scale-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out_dir"
out_dir="$(cd "$out_dir" && pwd)"
if [[ -n "$(ls -A "$out_dir")" ]]; then
  echo "bench_scale: $out_dir is not empty" >&2
  exit 2
fi

# The report: one JSON line per run from the sampled values (environment) and the run's files;
# `table` turns results.jsonl into the table.
IFS= read -r -d '' REPORT_PY <<'PY' || true
import json, os, re, sys
from pathlib import Path

def num(x):
    return float(x) if x not in (None, "") else None

def child_cpu(path):
    lines = Path(path).read_text().split("\n")
    total = 0.0
    for part in lines[1].split():
        m = re.match(r"(\d+)m([\d.]+)s", part)
        total += 60 * int(m.group(1)) + float(m.group(2))
    return total

def busy_pct(a, b):
    if not a or not b:
        return None
    (b0, t0), (b1, t1) = map(int, a.split()), map(int, b.split())
    return round(100.0 * (b1 - b0) / (t1 - t0), 1) if t1 > t0 else None

def read_json(p):
    try:
        return json.loads(Path(p).read_text())
    except (OSError, ValueError):
        return {}

def line():
    e = os.environ
    run, clk = Path(e["BS_RUN"]), float(e["BS_CLK"])
    t0, t_ready, t_end = num(e["BS_T0"]), num(e["BS_T_READY"]), num(e["BS_T_END"])
    summary, ready = read_json(run / "summary.json"), read_json(run / "ready.json")
    cpu = {"agents": 0.0, "world": 0.0, "recorder": 0.0}
    for row in e["BS_PROC_CPU"].split("\n"):
        if row:
            name, ticks = row.split()
            cpu["agents" if name.startswith("agent") else name] += int(ticks) / clk
    rss = [int(k) / 1024.0 for k in e["BS_MID_RSS"].split()]
    late = plans = 0
    for log in sorted((run / "logs").glob("agent_*.log")):
        text = log.read_text(errors="replace")
        m = re.findall(r"(\d+) plans, \d+ failed, (\d+) late", text)
        if m:
            late += int(m[-1][1])
        m = re.findall(r"stopping: (\d+) plans", text)
        if m:
            plans += int(m[-1])
    world = (run / "logs" / "world.log")
    wtext = world.read_text(errors="replace") if world.exists() else ""
    m = re.search(r"achieved rtf ([\d.]+).*?late ticks (\d+)", wtext)
    flight_cores = None
    if t_ready and t_end and t_end > t_ready and e["BS_CPU_END"]:
        flight_cores = (int(e["BS_CPU_END"]) - int(e["BS_CPU_READY"])) / clk / (t_end - t_ready)
    r = {
        "agents": int(e["BS_N"]), "rtf_set": float(e["BS_RTF"]), "tick_hz": float(e["BS_TICK"]),
        "exit": int(e["BS_RC"]), "load_avg_start": e["BS_LOAD"], "load_avg_end": e["BS_LOAD_END"],
        "cpus": int(e["BS_CPUS"]),
        "ready_s": round(t_ready - t0, 2) if t_ready else None,
        "discovery_s": ready.get("discovery_s"),
        "rtf": summary.get("real_time_factor"),
        "world_rtf": float(m.group(1)) if m else None,
        "world_late_ticks": int(m.group(2)) if m else None,
        "sim_s": summary.get("sim_duration_s"), "wall_s": round(num(e["BS_T_EXIT"]) - t0, 1),
        "cpu_run_s": round(sum(cpu.values()), 1), "cpu_agents_s": round(cpu["agents"], 1),
        "cpu_world_s": round(cpu["world"], 1), "cpu_recorder_s": round(cpu["recorder"], 1),
        "cpu_rusage_s": round(child_cpu(e["BS_TIMES1"]) - child_cpu(e["BS_TIMES0"]), 1),
        "cpu_discovery_s": round(int(e["BS_CPU_READY"]) / clk, 1) if e["BS_CPU_READY"] else None,
        "cpu_discovery_agents_s":
            round(int(e["BS_CPU_READY_AGENTS"]) / clk, 1) if e["BS_CPU_READY_AGENTS"] else None,
        "flight_cores": round(flight_cores, 2) if flight_cores is not None else None,
        "sys_busy_discovery_pct": busy_pct(e["BS_STAT0"], e["BS_STAT_READY"]),
        "sys_busy_flight_pct": busy_pct(e["BS_STAT_READY"], e["BS_STAT_END"]),
        "rss_agent_mean_mib": round(sum(rss) / len(rss), 1) if rss else None,
        "rss_agent_max_mib": round(max(rss), 1) if rss else None,
        "rss_agent_peak_mib": round(int(e["BS_PEAK_RSS"]) / 1024.0, 1) or None,
        "rss_samples": len(rss),
        "latency_p50_ms": summary.get("latency_p50_ms"),
        "latency_p99_ms": summary.get("latency_p99_ms"),
        "e_dist_mean": summary.get("e_dist_mean"), "e_dist_final": summary.get("e_dist_final"),
        "collisions_obstacle": summary.get("collisions_obstacle"),
        "collisions_agent": summary.get("collisions_agent"),
        "agents_reached_goal": summary.get("agents_reached_goal"),
        "t_plan_mean_ms": summary.get("t_plan_mean_ms"), "plans": plans, "late_plans": late,
        "plan_failures": summary.get("plan_failures"),
        "processes_crashed": summary.get("processes_crashed"),
    }
    ok = lambda v, f: v is not None and f(v)
    r["targets"] = {"rtf_ge_0.5": ok(r["rtf"], lambda v: v >= 0.5),
                    "ready_le_45s": ok(r["ready_s"], lambda v: v <= 45),
                    "rss_le_40mib": ok(r["rss_agent_max_mib"], lambda v: v <= 40)}
    print(json.dumps(r))

def table():
    cols = [("agents", "N"), ("rtf_set", "rtf set"), ("tick_hz", "tick"), ("exit", "exit"),
            ("ready_s", "ready s"), ("discovery_s", "disc s"), ("rtf", "rtf"),
            ("cpu_run_s", "cpu s"), ("flight_cores", "cores"),
            ("sys_busy_flight_pct", "busy %"), ("rss_agent_mean_mib", "rss mean"),
            ("rss_agent_max_mib", "rss max"), ("latency_p50_ms", "p50 ms"),
            ("latency_p99_ms", "p99 ms"), ("e_dist_mean", "e_dist"),
            ("collisions_obstacle", "col obs"), ("collisions_agent", "col agt"),
            ("agents_reached_goal", "goal"), ("late_plans", "late"),
            ("load_avg_start", "load")]
    def cell(v):
        if v is None:
            return "-"
        return f"{v:.3g}" if isinstance(v, float) else str(v)
    rows = [[h for _, h in cols]]
    for text in open(sys.argv[2]):
        r = json.loads(text)
        rows.append([cell(r.get(k)) for k, _ in cols])
    w = [max(len(row[i]) for row in rows) for i in range(len(cols))]
    for row in rows:
        print("  ".join(c.rjust(w[i]) for i, c in enumerate(row)))

line() if sys.argv[1] == "line" else table()
PY

clk_tck="$(getconf CLK_TCK)"
exec {nap_fd}<> <(:)  # a pipe nobody writes to: `read -t` on it sleeps without a fork

# Helpers set REPLY instead of printing, so the 5 Hz sampling loop forks nothing.
nap() { read -r -t "$1" -u "$nap_fd" _ || true; }
cpuStat() {  # REPLY = "busy total" jiffies of all CPUs (busy excludes idle and iowait)
  local label user nice system idle iowait irq softirq steal rest
  read -r label user nice system idle iowait irq softirq steal rest </proc/stat
  REPLY="$((user + nice + system + irq + softirq + steal)) $((user + nice + system + idle + iowait + irq + softirq + steal))"
}
procStat() {  # REPLY = "state utime+stime" of a process, or "X 0" when it is gone
  local line=""
  { read -r line </proc/"$1"/stat; } 2>/dev/null || true
  if [[ -z "$line" ]]; then REPLY="X 0"; return; fi
  local -a f
  read -r -a f <<<"${line##*) }"
  REPLY="${f[0]} $((f[11] + f[12]))"
}
procRssKib() {  # REPLY = VmRSS in KiB, or empty when the process is gone
  local key value unit
  REPLY=""
  { while read -r key value unit; do
      if [[ "$key" == "VmRSS:" ]]; then REPLY="$value"; return; fi
    done </proc/"$1"/status; } 2>/dev/null || true
}
alive() { procStat "$1"; [[ "${REPLY%% *}" != X && "${REPLY%% *}" != Z ]]; }

runOne() {
  local n="$1" rtf="$2" tick="$3"
  local run="$out_dir/n$n" log="$out_dir/n$n.launch.log"
  local load_start
  read -r load_start </proc/loadavg
  load_start="${load_start% *}" && load_start="${load_start% *}"
  echo "bench_scale: N=$n rtf=$rtf tick_hz=$tick (load average $load_start) -> $run" >&2

  local stat0 stat_ready="" stat_end="" t0 t_ready="" t_end="" cpu_ready="" cpu_end=""
  local cpu_ready_agents=""
  cpuStat && stat0="$REPLY"
  times >"$out_dir/.times0"
  t0="$EPOCHREALTIME"
  "$launcher" run "$scenario" --out "$run" --quiet --timeout "$timeout_s" \
    --set "agents.count=$n" --set "world.clock.real_time_factor=$rtf" \
    --set "world.clock.tick_hz=$tick" "${extra_sets[@]}" >"$log" 2>&1 &
  local lpid=$!

  local -A cpu_last=() role=()
  local -a pids=() agent_pids=()
  local duration="" mid_rss="" peak_rss=0 world_pid="" tick_no=0 termed=0 start_s="$EPOCHSECONDS"
  while alive "$lpid"; do
    nap 0.2
    tick_no=$((tick_no + 1))
    local t="$EPOCHREALTIME" just_ready=0 flying=0
    if ((${#pids[@]} == 0)) && [[ -f "$run/processes.json" ]]; then
      local name pid
      while read -r name pid; do
        pids+=("$pid") && role[$pid]="$name"
        [[ "$name" == agent_* ]] && agent_pids+=("$pid")
        [[ "$name" == world ]] && world_pid="$pid"
      done < <(python3 -c 'import json, sys
for p in json.load(open(sys.argv[1]))["processes"]: print(p["name"], p["pid"])' \
        "$run/processes.json" 2>/dev/null || true)
    fi
    if [[ -z "$duration" && -f "$run/scenario.yaml" ]]; then
      local key value
      while read -r key value; do
        [[ "$key" == duration_s: ]] && duration="${value%%.*}" && break
      done <"$run/scenario.yaml"
    fi
    if [[ -z "$t_ready" && -f "$run/ready.json" ]]; then
      t_ready="$t" just_ready=1
      cpuStat && stat_ready="$REPLY"
    fi
    if [[ -n "$t_ready" && -n "$world_pid" ]] && alive "$world_pid"; then flying=1; fi
    # CPU of every process of the run once a second (its last value is its total) and at ready.
    if ((tick_no % 5 == 0 || just_ready == 1)); then
      local pid total=0 agents_total=0
      for pid in "${pids[@]}"; do
        procStat "$pid"
        ((${REPLY#* } > 0)) && cpu_last[$pid]="${REPLY#* }"
        total=$((total + ${cpu_last[$pid]:-0}))
        [[ "${role[$pid]}" == agent_* ]] && agents_total=$((agents_total + ${cpu_last[$pid]:-0}))
      done
      ((just_ready == 1)) && cpu_ready="$total" cpu_ready_agents="$agents_total"
      if ((flying == 1)); then
        cpu_end="$total" t_end="$t"
        cpuStat && stat_end="$REPLY"
      fi
    fi
    # Agents' RSS: one snapshot once sim time passes half the duration; the peak every 5 s.
    if ((flying == 1)); then
      local take_mid=0 sim=""
      if [[ -z "$mid_rss" && -n "$duration" && -f "$run/progress.json" ]]; then
        local prog=""
        read -r prog <"$run/progress.json" || true
        [[ "$prog" =~ \"sim_time_s\":\ *([0-9]+) ]] && sim="${BASH_REMATCH[1]}"
        [[ -n "$sim" ]] && ((2 * sim >= duration)) && take_mid=1
      fi
      if ((take_mid == 1 || tick_no % 25 == 0)); then
        local pid list=""
        for pid in "${agent_pids[@]}"; do
          procRssKib "$pid"
          if [[ -z "$REPLY" ]]; then echo "DEBUG no rss for $pid ${role[$pid]}" >&2; continue; fi
          list+="$REPLY "
          ((REPLY > peak_rss)) && peak_rss="$REPLY"
        done
        ((take_mid == 1)) && mid_rss="$list"
      fi
    fi
    local elapsed=$((EPOCHSECONDS - start_s))
    if ((termed == 0 && elapsed > timeout_s + 30)) || ((termed == 1 && elapsed > timeout_s + 45)); then
      echo "bench_scale: N=$n overran the timeout: SIGTERM to launcher $lpid" >&2
      kill -TERM "$lpid" 2>/dev/null || true
      termed=$((termed + 1))
    fi
  done
  local rc=0
  wait "$lpid" || rc=$?
  local t_exit="$EPOCHREALTIME" load_end proc_cpu="" p
  times >"$out_dir/.times1"
  read -r load_end </proc/loadavg
  load_end="${load_end% *}" && load_end="${load_end% *}"
  for p in "${pids[@]}"; do proc_cpu+="${role[$p]} ${cpu_last[$p]:-0}"$'\n'; done

  BS_N="$n" BS_RTF="$rtf" BS_TICK="$tick" BS_RC="$rc" BS_RUN="$run" BS_CLK="$clk_tck" \
    BS_T0="$t0" BS_T_READY="$t_ready" BS_T_END="$t_end" BS_T_EXIT="$t_exit" \
    BS_STAT0="$stat0" BS_STAT_READY="$stat_ready" BS_STAT_END="$stat_end" \
    BS_CPU_READY="$cpu_ready" BS_CPU_READY_AGENTS="$cpu_ready_agents" BS_CPU_END="$cpu_end" BS_MID_RSS="$mid_rss" BS_PEAK_RSS="$peak_rss" \
    BS_LOAD="$load_start" BS_LOAD_END="$load_end" BS_CPUS="$(nproc)" BS_PROC_CPU="$proc_cpu" \
    BS_TIMES0="$out_dir/.times0" BS_TIMES1="$out_dir/.times1" \
    python3 -c "$REPORT_PY" line >>"$out_dir/results.jsonl"
  rm -f "$out_dir/.times0" "$out_dir/.times1"
  tail -n1 "$out_dir/results.jsonl"
}

for n in $agents_list; do
  if [[ -n "$rtf_all" ]]; then rtf="$rtf_all"; elif ((n <= 20)); then rtf=1.0; else rtf=0.5; fi
  if [[ -n "$tick_all" ]]; then tick="$tick_all"; elif ((n <= 60)); then tick=50; else tick=25; fi
  runOne "$n" "$rtf" "$tick"
done
python3 -c "$REPORT_PY" table "$out_dir/results.jsonl"
echo "bench_scale: results in $out_dir" >&2
