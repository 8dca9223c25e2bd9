#!/usr/bin/env bash
# One run across three hosts: three network namespaces (veth pairs on a bridge in a fourth) stand
# in for hosts, 7 agents each, started by `flip_launch run --hosts` through `ip netns exec`.
# Checks what a user would: every agent at the goal, no collision, the two link rules that cross
# hosts delayed exactly those links, one merged run directory, and nothing left behind
# (namespaces, processes, part directories). Needs root (CAP_NET_ADMIN, CAP_SYS_ADMIN).
# usage: netns_hosts_test.sh BUILD_DIR SCENARIO_DIR
set -euo pipefail

build="$1"
scenarios="$2"
launcher="$build/tools/flip_launch"
fail() { echo "FAIL: $*" >&2; exit 1; }
[[ -x "$launcher" ]] || fail "$launcher was not built"
[[ "$(id -u)" == 0 ]] || fail "needs root to create network namespaces (CI runs as root)"

tag="flipt$$"  # every name this test creates starts with it
work="$(mktemp -d /tmp/flip-netns-test-XXXXXX)"
launch_pid=""
cleanup() {
  local rc=$?
  if [[ -n "$launch_pid" ]] && kill -0 "$launch_pid" 2>/dev/null; then
    kill -TERM -- "-$launch_pid" 2>/dev/null || true  # the launcher's own job group
    sleep 2
    kill -KILL -- "-$launch_pid" 2>/dev/null || true
  fi
  for ns in "$tag-h1" "$tag-h2" "$tag-h3" "$tag-sw"; do
    ip netns del "$ns" 2>/dev/null || true  # deleting a namespace removes its veth ends too
  done
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT INT TERM

# The hosts: 10.251.0.1-3 on a bridge; loopback up in each (Fast DDS opens it too).
ip netns add "$tag-sw"
ip -n "$tag-sw" link add br0 type bridge
ip -n "$tag-sw" link set br0 up
for k in 1 2 3; do
  ip netns add "$tag-h$k"
  ip link add "$tag-e$k" netns "$tag-h$k" type veth peer name "p$k" netns "$tag-sw"
  ip -n "$tag-sw" link set "p$k" master br0 up
  ip -n "$tag-h$k" addr add "10.251.0.$k/24" dev "$tag-e$k"
  ip -n "$tag-h$k" link set "$tag-e$k" up
  ip -n "$tag-h$k" link set lo up
  mkdir -m 1777 -p "$work/locks$k" "$work/host$k"
done
# Reachability: a datagram from host 3 to host 1 (bash's /dev/udp; no ping on a minimal host).
ip netns exec "$tag-h3" bash -c "echo > /dev/udp/10.251.0.1/9" || fail "host 3 cannot send to host 1"

hosts="$work/hosts.yaml"
{
  echo "hosts:"
  for k in 1 2 3; do
    echo "  - address: 10.251.0.$k"
    echo "    exec: [ip, netns, exec, $tag-h$k]"
    echo "    run_root: $work/host$k"
    echo "    lock_dir: $work/locks$k"
  done
} >"$hosts"

# 21 agents: 0..6 on host 1 (with the world and the recorder), 7..13 on host 2, 14..20 on host 3.
# Two impaired links, each across hosts: agent 20 (host 3) -> agent 0 (host 1) and
# agent 10 (host 2) -> agent 15 (host 3), 80 ms each.
set -m  # the launcher in its own process group, ended by id on failure
"$launcher" run "$scenarios/smoke20.yaml" --agents 21 --hosts "$hosts" --out "$work/run" \
  --set 'network.links=[{from: 20, to: 0, latency_ms: 80}, {from: 10, to: 15, latency_ms: 80}]' \
  >"$work/launch.log" 2>&1 &
launch_pid=$!
set +m
rc=0
wait "$launch_pid" || rc=$?
launch_pid=""
cat "$work/launch.log"
[[ "$rc" == 0 ]] || fail "flip_launch run --hosts exited $rc"

run="$work/run"
python3 - "$run" <<'PY' || fail "the merged run directory does not show the expected flight"
import csv, json, sys
from pathlib import Path
run = Path(sys.argv[1])
summary = json.loads((run / "summary.json").read_text())
assert summary["agents"] == 21, summary["agents"]
assert summary["agents_reached_goal"] == 21, f"{summary['agents_reached_goal']} of 21 at the goal"
assert summary["collisions_obstacle"] == 0 and summary["collisions_agent"] == 0, "a collision"
assert summary["processes_crashed"] == 0, summary["processes_crashed"]
assert summary["hosts"] == ["10.251.0.1", "10.251.0.2", "10.251.0.3"], summary["hosts"]
# Clocks not declared synchronized: latencies of the 14 agents on hosts 2 and 3 are unknown,
# those of host 1's agents measured.
assert summary["latency_unknown_samples"] > 0, summary["latency_unknown_samples"]
assert summary["latency_p50_ms"] is not None
procs = json.loads((run / "processes.json").read_text())
names = {p["name"]: p for p in procs["processes"]}
assert len(names) == 23, sorted(names)
for name, p in names.items():
    assert p["state"] in ("exited", "stopped"), (name, p["state"])
    assert Path(p["log"]).is_file(), p["log"]
part = lambda a: 1 if a < 7 else 2 if a < 14 else 3
for a in range(21):
    assert names[f"agent_{a:03d}"]["part"] == part(a), (a, names[f"agent_{a:03d}"]["part"])
assert names["world"]["part"] == 1 and names["recorder"]["part"] == 1
# Per receiving participant: datagrams the emulated network delayed, and their mean delay.
delayed, delay = {}, {}
with open(run / "network.csv") as f:
    for row in csv.DictReader(f):
        p = int(row["participant"])
        delayed[p] = int(row["datagrams_delayed"])
        delay[p] = float(row["delay_mean_ms"])
for p in (0, 15):
    assert delayed.get(p, 0) > 0, f"agent {p}: no datagram delayed"
    assert 70 <= delay[p] <= 90, f"agent {p}: mean delay {delay[p]} ms, asked 80"
others = [p for p in delayed if p not in (0, 15) and delayed[p] > 0]
assert not others, f"delayed without a rule: {others}"
print(f"ok: 21/21 at the goal, 0 collisions, delays {delay[0]:.1f} and {delay[15]:.1f} ms")
PY

# Nothing left behind: no part directory or scenario copy on any host, no process of the run.
for k in 1 2 3; do
  [[ -z "$(ls -A "$work/host$k")" ]] || fail "host $k kept $(ls -A "$work/host$k")"
done
if ps -eo args= | grep -F -- "$work" | grep -v -F -e grep -e netns_hosts_test >/dev/null; then
  ps -eo pid=,args= | grep -F -- "$work" | grep -v -F -e grep -e netns_hosts_test >&2
  fail "processes of the run are still running"
fi
echo "PASS"
