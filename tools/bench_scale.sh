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
                          [--scenario FILE] [--keep-geometry] [--set key=value ...]
                          [--timeout S] [--agent-nice N] [--build-dir DIR]

  --agents LIST   swarm sizes, flown one after the other (default "20 60 120")
  --rtf R         world.clock.real_time_factor for every size (default: per size, below)
  --tick-hz H     world.clock.tick_hz for every size (default: per size, below)
  --out DIR       results directory, new or empty (default runs/bench-scale-<time>): per size N
                  the run directory nN/ and the launcher's output nN.launch.log; results.jsonl
  --scenario F    base scenario (default scenarios/smoke20.yaml); each size sets agents.count
  --keep-geometry only set agents.count on smoke20. By default a cube of more than 27 agents
                  (k x k x k, k > 3) is lifted so its bottom layer flies 1 m above the ground,
                  and the forest is widened and raised around it at smoke20's obstacle density
                  (otherwise the bottom layer starts below z = 0); other scenarios are kept as is
  --set k=v       extra override for every run (repeatable), applied after the script's own
  --timeout S     wall seconds a run may take, discovery included (default 420)
  --agent-nice N  flip_launch run --agent-nice N: the agents N nice levels below the world
                  (default 19, flip_launch's; docs/processes.md, "Priorities")
  --build-dir D   build directory of flip_launch and the processes ($FLIP_BUILD_DIR, or build)

Per-size defaults (chosen by measurement, docs/benchmarks.md "Runtime scale"):
  N <= 60: real_time_factor 1.0, tick_hz 50;  60 < N <= 120: 1.0, 25 Hz;  N > 120: 0.5, 25 Hz
  (the targets' factors).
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
fit_geometry=1
timeout_s=420
agent_nice=19
extra_sets=()
while (($# > 0)); do
  case "$1" in
    --agents) agents_list="$2"; shift 2 ;;
    --rtf) rtf_all="$2"; shift 2 ;;
    --tick-hz) tick_all="$2"; shift 2 ;;
    --out) out_dir="$2"; shift 2 ;;
    --scenario) scenario="$2"; fit_geometry=0; shift 2 ;;
    --keep-geometry) fit_geometry=0; shift ;;
    --set) extra_sets+=(--set "$2"); shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --agent-nice) agent_nice="$2"; shift 2 ;;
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

def shell_cpu(path, line):
    lines = Path(path).read_text().split("\n")
    total = 0.0
    for part in lines[line].split():
        m = re.match(r"(\d+)m([\d.]+)s", part)
        total += 60 * int(m.group(1)) + float(m.group(2))
    return total

def busy_pct(a, b):
    if not a or not b:
        return None
    (b0, t0), (b1, t1) = map(int, a.split()), map(int, b.split())
    return round(100.0 * (b1 - b0) / (t1 - t0), 1) if t1 > t0 else None

def other_cores(a, b, run_ticks, wall, clk):
    if not a or not b or run_ticks is None or not wall:
        return None
    busy = int(b.split()[0]) - int(a.split()[0])
    return round((busy - run_ticks) / clk / wall, 2)

def udp_delta(a, b, i):
    return int(b.split()[i]) - int(a.split()[i]) if a and b else None

def read_json(p):
    try:
        return json.loads(Path(p).read_text())
    except (OSError, ValueError):
        return {}

class Env(dict):
    def __missing__(self, key):
        return ""

def line():
    e = Env(os.environ)
    run, clk = Path(e["BS_RUN"]), float(e["BS_CLK"])
    t0, t_ready, t_end = num(e["BS_T0"]), num(e["BS_T_READY"]), num(e["BS_T_END"])
    summary, ready = read_json(run / "summary.json"), read_json(run / "ready.json")
    try:  # the launcher's start line names the run's endpoint discovery protocol
        launch_log = (run.parent / f"n{e['BS_N']}.launch.log").read_text()
        found = re.search(r"\((\w+) endpoint discovery\)", launch_log)
        discovery = found.group(1) if found else None
    except OSError:
        discovery = None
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
        "agent_nice": int(e["BS_NICE"]),
        "exit": int(e["BS_RC"]), "load_avg_start": e["BS_LOAD"], "load_avg_end": e["BS_LOAD_END"],
        "cpus": int(e["BS_CPUS"]), "endpoint_discovery": discovery,
        "ready_s": round(t_ready - t0, 2) if t_ready else None,
        "discovery_s": ready.get("discovery_s"),
        "rtf": summary.get("real_time_factor"),
        "world_rtf": float(m.group(1)) if m else None,
        "world_late_ticks": int(m.group(2)) if m else None,
        "sim_s": summary.get("sim_duration_s"), "wall_s": round(num(e["BS_T_EXIT"]) - t0, 1),
        "cpu_run_s": round(sum(cpu.values()), 1), "cpu_agents_s": round(cpu["agents"], 1),
        "cpu_world_s": round(cpu["world"], 1), "cpu_recorder_s": round(cpu["recorder"], 1),
        "cpu_rusage_s": round(shell_cpu(e["BS_TIMES1"], 1) - shell_cpu(e["BS_TIMES0"], 1), 1),
        "sampler_cpu_s": round(shell_cpu(e["BS_TIMES1"], 0) - shell_cpu(e["BS_TIMES0"], 0), 1),
        "udp_out_discovery": udp_delta(e["BS_UDP0"], e["BS_UDP_READY"], 0),
        "udp_rcvbuf_errors_discovery": udp_delta(e["BS_UDP0"], e["BS_UDP_READY"], 1),
        "udp_out": udp_delta(e["BS_UDP0"], e["BS_UDP_EXIT"], 0),
        "udp_rcvbuf_errors": udp_delta(e["BS_UDP0"], e["BS_UDP_EXIT"], 1),
        "cpu_discovery_s": round(int(e["BS_CPU_READY"]) / clk, 1) if e["BS_CPU_READY"] else None,
        "cpu_discovery_agents_s":
            round(int(e["BS_CPU_READY_AGENTS"]) / clk, 1) if e["BS_CPU_READY_AGENTS"] else None,
        "flight_cores": round(flight_cores, 2) if flight_cores is not None else None,
        "sys_busy_discovery_pct": busy_pct(e["BS_STAT0"], e["BS_STAT_READY"]),
        "sys_busy_flight_pct": busy_pct(e["BS_STAT_READY"], e["BS_STAT_END"]),
        "other_cores_discovery": other_cores(
            e["BS_STAT0"], e["BS_STAT_READY"], int(e["BS_CPU_READY"] or 0) if t_ready else None,
            (t_ready - t0) if t_ready else None, clk),
        "other_cores_flight": other_cores(
            e["BS_STAT_READY"], e["BS_STAT_END"],
            int(e["BS_CPU_END"]) - int(e["BS_CPU_READY"]) if e["BS_CPU_END"] else None,
            (t_end - t_ready) if t_ready and t_end else None, clk),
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
    ok = lambda v, f: r["exit"] == 0 and v is not None and f(v)
    # The targets of docs/benchmarks.md ("Runtime scale"): 120 agents in real time, ready within
    # 20 s; 240 at half real time, ready within 60 s, 40 MiB per agent, trajectory latency p99
    # below one replanning period (1 s of sim time = 1/rtf wall s), everyone at the goal, nothing
    # collided. Smaller swarms are held to the 120-agent targets.
    n = r["agents"]
    if n <= 120:
        r["targets"] = {"rtf_ge_1.0": ok(r["rtf"], lambda v: v >= 0.995),
                        "ready_le_20s": ok(r["ready_s"], lambda v: v <= 20),
                        "rss_le_40mib": ok(r["rss_agent_max_mib"], lambda v: v <= 40)}
    else:
        period_ms = 1000.0 / r["rtf_set"]
        r["targets"] = {"rtf_ge_0.5": ok(r["rtf"], lambda v: v >= 0.495),
                        "ready_le_60s": ok(r["ready_s"], lambda v: v <= 60),
                        "rss_le_40mib": ok(r["rss_agent_max_mib"], lambda v: v <= 40),
                        "latency_p99_lt_period": ok(r["latency_p99_ms"],
                                                    lambda v: v < period_ms),
                        "all_at_goal": ok(r["agents_reached_goal"], lambda v: v == n),
                        "no_collision": ok((r["collisions_obstacle"] or 0) +
                                           (r["collisions_agent"] or 0), lambda v: v == 0)}
    print(json.dumps(r))

def table():
    cols = [("agents", "N"), ("endpoint_discovery", "edp"), ("rtf_set", "rtf set"),
            ("tick_hz", "tick"), ("exit", "exit"),
            ("ready_s", "ready s"), ("discovery_s", "disc s"), ("rtf", "rtf"),
            ("cpu_run_s", "cpu s"), ("cpu_discovery_s", "disc cpu s"), ("flight_cores", "cores"),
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
udpStat() {  # REPLY = "OutDatagrams RcvbufErrors" of the host's UDP (/proc/net/snmp)
  local label rest header=1
  REPLY="0 0"
  while read -r label rest; do
    [[ "$label" == Udp: ]] || continue
    if ((header == 1)); then header=0; continue; fi
    local -a f
    read -r -a f <<<"$rest"
    REPLY="${f[3]} ${f[4]}"
    return
  done </proc/net/snmp
}
alive() { procStat "$1"; [[ "${REPLY%% *}" != X && "${REPLY%% *}" != Z ]]; }

# Overrides that fit smoke20's forest to a cube of n agents at 1.8 m spacing (nothing up to 27).
geometrySets() {
  local n="$1"
  ((fit_geometry == 1)) || return 0
  awk -v n="$n" 'BEGIN {
    k = 1; while (k * k * k < n) k++
    if (k <= 3) exit
    half = (k - 1) * 1.8 / 2; z = 1.0 + half
    ceiling = int(z + half + 1.5); if (ceiling < z + half + 1.5) ceiling++
    y = int(half + 6); if (y < half + 6) y++
    printf "agents.start_center=[0, 0, %.1f]\nagents.goal_center=[30, 0, %.1f]\n", z, z
    printf "world.map.forest.region_min=[8, -%d, 0]\nworld.map.forest.region_max=[22, %d, %d]\n", y, y, ceiling
    printf "world.map.forest.height_m=[%d, %d]\n", ceiling - 1, ceiling
    printf "world.map.forest.obstacle_count=%d\n", int(10 * 2 * y / 12 + 0.5)
  }'
}

# State of the run being measured (globals, so the sampling helpers stay small):
# M holds every value handed to the report (as BS_<key>), CPU_LAST/ROLE are per PID.
declare -A M=() CPU_LAST=() ROLE=()
PIDS=() AGENT_PIDS=()
WORLD_PID="" DURATION="" RUN="" LPID=""

loadAverage() {  # REPLY = the three load averages
  local a b c rest
  read -r a b c rest </proc/loadavg
  REPLY="$a $b $c"
}

# Reads RUN/processes.json once it exists (names and PIDs) and the flown duration.
loadRunFiles() {
  if ((${#PIDS[@]} == 0)) && [[ -f "$RUN/processes.json" ]]; then
    local name pid
    while read -r name pid; do
      PIDS+=("$pid") && ROLE[$pid]="$name"
      [[ "$name" == agent_* ]] && AGENT_PIDS+=("$pid")
      [[ "$name" == world ]] && WORLD_PID="$pid"
    done < <(python3 -c 'import json, sys
for p in json.load(open(sys.argv[1]))["processes"]: print(p["name"], p["pid"])' \
      "$RUN/processes.json" 2>/dev/null || true)
  fi
  if [[ -z "$DURATION" && -f "$RUN/scenario.yaml" ]]; then
    local key value
    while read -r key value; do
      [[ "$key" == duration_s: ]] && DURATION="${value%%.*}" && break
    done <"$RUN/scenario.yaml"
  fi
}

# utime+stime of every process of the run (the last value seen is its total). $1: at ready,
# $2: flying (then the flight's end moves here).
sampleCpu() {
  local pid total=0 agents=0
  for pid in "${PIDS[@]}"; do
    procStat "$pid"
    ((${REPLY#* } > 0)) && CPU_LAST[$pid]="${REPLY#* }"
    total=$((total + ${CPU_LAST[$pid]:-0}))
    [[ "${ROLE[$pid]}" == agent_* ]] && agents=$((agents + ${CPU_LAST[$pid]:-0}))
  done
  if (($1 == 1)); then M[CPU_READY]="$total" M[CPU_READY_AGENTS]="$agents"; fi
  if (($2 == 1)); then
    M[CPU_END]="$total" M[T_END]="$EPOCHREALTIME"
    cpuStat && M[STAT_END]="$REPLY"
  fi
}

# Agents' VmRSS: the peak on every call, and the mid-flight snapshot once sim time passed half
# the duration (progress.json). $1: 1 = a periodic peak sample is due.
sampleRss() {
  local take_mid=0
  if [[ -z "${M[MID_RSS]:-}" && -n "$DURATION" && -f "$RUN/progress.json" ]]; then
    local prog=""
    read -r prog <"$RUN/progress.json" || true
    if [[ "$prog" =~ \"sim_time_s\":\ *([0-9]+) ]] && ((2 * BASH_REMATCH[1] >= DURATION)); then
      take_mid=1
    fi
  fi
  ((take_mid == 1 || $1 == 1)) || return 0
  local pid list=""
  for pid in "${AGENT_PIDS[@]}"; do
    procRssKib "$pid"
    [[ -n "$REPLY" ]] || continue
    list+="$REPLY "
    ((REPLY > M[PEAK_RSS])) && M[PEAK_RSS]="$REPLY"
  done
  if ((take_mid == 1)); then M[MID_RSS]="$list"; fi
}

# Flies one size and appends its JSON line to results.jsonl.
runOne() {
  local n="$1" rtf="$2" tick="$3" g
  local -a geometry=()
  while read -r g; do [[ -n "$g" ]] && geometry+=(--set "$g"); done < <(geometrySets "$n")
  M=([N]="$n" [RTF]="$rtf" [TICK]="$tick" [NICE]="$agent_nice" [CLK]="$clk_tck" [CPUS]="$(nproc)" [PEAK_RSS]=0)
  CPU_LAST=() ROLE=() PIDS=() AGENT_PIDS=() WORLD_PID="" DURATION="" RUN="$out_dir/n$n"
  loadAverage && M[LOAD]="$REPLY"
  echo "bench_scale: N=$n rtf=$rtf tick_hz=$tick (load average ${M[LOAD]}) -> $RUN" >&2
  M[RUN]="$RUN" M[TIMES0]="$out_dir/.times0" M[TIMES1]="$out_dir/.times1"
  cpuStat && M[STAT0]="$REPLY"
  udpStat && M[UDP0]="$REPLY"
  times >"${M[TIMES0]}"
  M[T0]="$EPOCHREALTIME"
  "$launcher" run "$scenario" --out "$RUN" --quiet --timeout "$timeout_s" --agent-nice "$agent_nice" \
    --set "agents.count=$n" --set "world.clock.real_time_factor=$rtf" \
    --set "world.clock.tick_hz=$tick" "${geometry[@]}" "${extra_sets[@]}" \
    >"$out_dir/n$n.launch.log" 2>&1 &
  LPID=$!

  local tick_no=0 termed=0 start_s="$EPOCHSECONDS"
  while alive "$LPID"; do
    nap 0.2
    tick_no=$((tick_no + 1))
    loadRunFiles
    local just_ready=0 flying=0
    if [[ -z "${M[T_READY]:-}" && -f "$RUN/ready.json" ]]; then
      M[T_READY]="$EPOCHREALTIME" && just_ready=1
      cpuStat && M[STAT_READY]="$REPLY"
      udpStat && M[UDP_READY]="$REPLY"
    fi
    if [[ -n "${M[T_READY]:-}" && -n "$WORLD_PID" ]] && alive "$WORLD_PID"; then flying=1; fi
    ((tick_no % 5 == 0 || just_ready == 1)) && sampleCpu "$just_ready" "$flying"
    ((flying == 1)) && sampleRss $((tick_no % 25 == 0 ? 1 : 0))
    local elapsed=$((EPOCHSECONDS - start_s))
    if ((elapsed > timeout_s + 30 + 15 * termed && termed < 2)); then
      echo "bench_scale: N=$n overran the timeout: SIGTERM to launcher $LPID" >&2
      kill -TERM "$LPID" 2>/dev/null || true
      termed=$((termed + 1))
    fi
  done
  M[RC]=0
  wait "$LPID" || M[RC]=$?
  M[T_EXIT]="$EPOCHREALTIME"
  times >"${M[TIMES1]}"
  udpStat && M[UDP_EXIT]="$REPLY"
  loadAverage && M[LOAD_END]="$REPLY"
  local p k
  M[PROC_CPU]=""
  for p in "${PIDS[@]}"; do M[PROC_CPU]+="${ROLE[$p]} ${CPU_LAST[$p]:-0}"$'\n'; done
  local -a env=()
  for k in "${!M[@]}"; do env+=("BS_$k=${M[$k]}"); done
  env "${env[@]}" python3 -c "$REPORT_PY" line >>"$out_dir/results.jsonl"
  rm -f "${M[TIMES0]}" "${M[TIMES1]}"
  tail -n1 "$out_dir/results.jsonl"
}

for n in $agents_list; do
  if [[ -n "$rtf_all" ]]; then rtf="$rtf_all"; elif ((n <= 120)); then rtf=1.0; else rtf=0.5; fi
  if [[ -n "$tick_all" ]]; then tick="$tick_all"; elif ((n <= 60)); then tick=50; else tick=25; fi
  runOne "$n" "$rtf" "$tick"
done
python3 -c "$REPORT_PY" table "$out_dir/results.jsonl"
echo "bench_scale: results in $out_dir" >&2
