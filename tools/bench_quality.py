#!/usr/bin/env python3
"""bench_quality.py: the planner's quality benchmark (`./flip bench quality`, docs/benchmarks.md).

Flies every cell below as a real multi-process run (flip_launch: one process per agent, the world,
the recorder), one after another, and checks each against its targets: every normal agent at its
goal, no collision of any kind (a collision with an abnormal agent counts), and the mean formation
error of the normal agents (e_dist_normal_mean) at or below the cell's bound (the FLIP paper's
Table I at that size). Prints one JSON line per cell as it finishes, then a table; keeps every run
directory and results.jsonl under --out.

Cells: the forest of scenarios/smoke20.yaml with 10, 20, 30 and 40 trunks, three seeds each;
smoke20 over a bursty network (200 ms latency, 50 ms jitter, about 30 % loss with
Gilbert-Elliott bursts); 75 agents with 1, 3 and 9 abnormal ones (hover, drift, wander); the
paper's elongated rectangle (20 agents, 13.5 m x 1.5 m) without and with obstacles; the shipped
cube scenarios of 20 to 100 agents.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# FLIP paper, Table I: mean e_dist of FLIP at 20, 40, 60, 80, 100 agents.
PAPER_E_DIST = {20: 0.368, 40: 0.607, 60: 0.736, 80: 0.935, 100: 1.258}


def forest(region_min, region_max, trunks, height):
    # The `world.map` block of a forest of `trunks` trunks (r 0.25-0.4 m) of `height` [lo, hi] m.
    return f"""    kind: forest
    forest:
      region_min: {region_min}
      region_max: {region_max}
      obstacle_count: {trunks}
      radius_m: [0.25, 0.4]
      height_m: {height}
      resolution_m: 0.1
"""


def smoke20(name, seed=20, obstacles=10, network="", extra=""):
    return f"""name: {name}
seed: {seed}
duration_s: 60
timeout_s: 420
agents:
  count: 20
  radius_m: 0.15
  start_center: [0, 0, 2.5]
  goal_center: [30, 0, 2.5]
  formation: {{shape: cube, spacing_m: 1.8}}
world:
  map:
{forest("[8, -6, 0]", "[22, 6, 6]", obstacles, "[5, 6]")}  clock: {{real_time_factor: 1.0, tick_hz: 50}}
planner: {{method: flip, max_vel: 1.8, max_acc: 4.0}}
{network}{extra}recorder: {{rate_hz: 10}}
"""


BURSTY = """network:
  default:
    latency_ms: 200
    jitter_ms: 50
    loss: 0.25
    gilbert_elliott: {p_good_to_bad: 0.02, p_bad_to_good: 0.25, loss_in_bad: 0.8}
"""


# Abnormal agents of the 75-agent cube (5 x 5 columns, 1.8 m apart), by count. Hovering ones sit
# in the middle of the formation and drifting ones (-0.3 m/s along x) start at its front, so most
# normal agents must pass them; wanderers (1.5 m around where they were) are spread out. No two
# abnormal agents can meet: none of them plans, so a collision between two of them would measure
# the schedule, not the planner. No other abnormal agent lies within 0.9 m of a drifting agent's
# line backwards, hovering and wandering agents keep their reach plus 0.9 m apart, and drifting
# lines are 1.8 m apart (checked against the start positions of the cube formation).
ABNORMAL75 = {
    1: [(9, "hover")],
    3: [(48, "hover"), (5, "drift"), (42, "wander")],
    9: [(9, "hover"), (7, "drift"), (18, "wander"), (33, "hover"), (59, "drift"), (66, "wander"),
        (48, "hover"), (36, "drift"), (74, "wander")],
}


def abnormal75(name, count):
    # Faults start at 3 s, before the forest (x = 8 m): hovering and wandering agents stay in the
    # start area and drifting ones fly back, so none of them meets a tree.
    lines = ["faults:"]
    for agent, kind in ABNORMAL75[count]:
        lines.append(f"  - {{agent: {agent}, type: {kind}, at_s: 3"
                     + (", params: {velocity_mps: [-0.3, 0, 0]}" if kind == "drift" else "")
                     + (", params: {radius_m: 1.5, speed_mps: 0.5}" if kind == "wander" else "")
                     + "}")
    return f"""name: {name}
seed: 75
duration_s: 70
timeout_s: 600
agents:
  count: 75
  radius_m: 0.15
  start_center: [0, 0, 4.6]
  goal_center: [30, 0, 4.6]
  formation: {{shape: cube, spacing_m: 1.8}}
world:
  map:
{forest("[8, -10, 0]", "[22, 10, 10]", 14, "[9, 10]")}  clock: {{real_time_factor: 0.6, tick_hz: 25}}
planner: {{method: flip, max_vel: 1.8, max_acc: 4.0}}
""" + "\n".join(lines) + "\nrecorder: {rate_hz: 10}\n"


def rectangle(name, obstacles):
    # 13.5 m x 1.5 m, 10 agents on each long edge (1.5 m apart), the long side across the flight.
    points = [f"[{x}, {-6.75 + 1.5 * i:.2f}, 0]" for x in (-0.75, 0.75) for i in range(10)]
    world = (forest("[8, -10, 0]", "[22, 10, 6]", 10, "[5, 6]") if obstacles
             else "    kind: empty\n")
    return f"""name: {name}
seed: 13
duration_s: 60
timeout_s: 420
agents:
  count: 20
  radius_m: 0.15
  start_center: [0, 0, 2.5]
  goal_center: [30, 0, 2.5]
  formation:
    shape: explicit
    points: [{", ".join(points)}]
world:
  map:
{world}  clock: {{real_time_factor: 1.0, tick_hz: 50}}
planner: {{method: flip, max_vel: 1.8, max_acc: 4.0}}
recorder: {{rate_hz: 10}}
"""


def cells(seeds):
    out = []
    for trunks in (10, 20, 30, 40):
        for k in range(seeds):
            name = f"forest{trunks}_s{k + 1}"
            out.append((name, smoke20(name, seed=20 + 100 * k, obstacles=trunks),
                        PAPER_E_DIST[20]))
    out.append(("bursty", smoke20("bursty", network=BURSTY), PAPER_E_DIST[20]))
    for count in (1, 3, 9):
        name = f"abnormal{count}_of_75"
        out.append((name, abnormal75(name, count), 0.5))
    out.append(("rectangle_free", rectangle("rectangle_free", False), 0.028))
    out.append(("rectangle_forest", rectangle("rectangle_forest", True), PAPER_E_DIST[20]))
    for n, file in ((20, "smoke20"), (40, "cube40"), (60, "cube60"), (80, "cube80"),
                    (100, "cube100")):
        out.append((f"cube{n}", os.path.join(ROOT, "scenarios", file + ".yaml"), PAPER_E_DIST[n]))
    return out


def fly(launch, scenario, run_dir, timeout):
    t0 = time.monotonic()
    log = run_dir + ".launch.log"
    with open(log, "w") as out:
        proc = subprocess.Popen([launch, "run", scenario, "--out", run_dir, "--quiet"],
                                stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            code = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 15)  # the launcher's own group: it tears its run down
            code = proc.wait()
    wall = time.monotonic() - t0
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        summary = {}
    return code, wall, summary


def collisions_seen(run_dir):
    """Every collision's start from the run's events: [agent, other or obstacle, sim time]."""
    seen = []
    try:
        with open(os.path.join(run_dir, "events.jsonl")) as f:
            for line in f:
                try:
                    e = json.loads(line)
                except ValueError:
                    continue
                if e.get("kind") in ("collision_agent", "collision_obstacle") and \
                        e.get("detail") == "start":
                    seen.append([e.get("agent"), e.get("other", "obstacle"), e.get("sim_time")])
    except OSError:
        pass
    return seen


def verdict(summary, code, bound):
    normal = summary.get("normal_agents")
    reached = summary.get("agents_reached_goal")
    collisions = (summary.get("collisions_obstacle") or 0) + (summary.get("collisions_agent") or 0)
    e = summary.get("e_dist_normal_mean")
    misses = []
    if code != 0:
        misses.append(f"flip run exited {code}")
    if normal is None or reached is None or reached < normal:
        misses.append(f"reached {reached}/{normal}")
    if collisions:
        misses.append(f"{collisions} collision(s)")
    if e is None or e > bound:
        misses.append(f"e_dist {e} > {bound}")
    return misses


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=os.path.join(ROOT, "runs",
                                                      time.strftime("bench-quality-%Y%m%d-%H%M%S")))
    parser.add_argument("--only", default="", help="a regular expression of the cells to fly")
    parser.add_argument("--seeds", type=int, default=3, help="seeds per forest density")
    parser.add_argument("--timeout", type=float, default=900, help="wall seconds per flight")
    parser.add_argument("--build-dir", default=os.environ.get("FLIP_BUILD_DIR",
                                                              os.path.join(ROOT, "build")))
    parser.add_argument("--list", action="store_true", help="list the cells and exit")
    args = parser.parse_args()
    todo = [c for c in cells(args.seeds) if re.search(args.only, c[0])]
    if args.list:
        for name, _, bound in todo:
            print(f"{name}  e_dist <= {bound}")
        return 0
    launch = os.path.join(args.build_dir, "tools", "flip_launch")
    if not os.access(launch, os.X_OK):
        print(f"bench_quality: {launch} is not built (./flip build)", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    results = []
    with open(os.path.join(args.out, "results.jsonl"), "a") as jsonl:
        for name, scenario, bound in todo:
            if not scenario.endswith(".yaml"):
                path = os.path.join(args.out, name + ".yaml")
                with open(path, "w") as f:
                    f.write(scenario)
                scenario = path
            code, wall, s = fly(launch, scenario, os.path.join(args.out, name), args.timeout)
            misses = verdict(s, code, bound)
            row = {"cell": name, "exit": code, "wall_s": round(wall, 1),
                   "agents": s.get("agents"), "normal_agents": s.get("normal_agents"),
                   "reached": s.get("agents_reached_goal"),
                   "collisions_obstacle": s.get("collisions_obstacle"),
                   "collisions_agent": s.get("collisions_agent"),
                   "e_dist_normal_mean": s.get("e_dist_normal_mean"), "e_dist_bound": bound,
                   "min_agent_distance_m": s.get("min_agent_distance_m"),
                   "min_obstacle_clearance_m": s.get("min_obstacle_clearance_m"),
                   "plans": s.get("plans"), "plan_failures": s.get("plan_failures"),
                   "rtf": s.get("real_time_factor"), "messages_dropped": s.get("messages_dropped"),
                   "collisions": collisions_seen(os.path.join(args.out, name)),
                   "pass": not misses, "misses": misses}
            print(json.dumps(row), flush=True)
            jsonl.write(json.dumps(row) + "\n")
            jsonl.flush()
            results.append(row)
    fmt = "{:<18} {:>6} {:>8} {:>6} {:>6} {:>8} {:>6} {:>7} {:>7} {:>5}  {}"
    print(fmt.format("cell", "agents", "reached", "c.obs", "c.agt", "e_dist", "bound",
                     "min a m", "fails", "wall", "verdict"))
    for r in results:
        e = r["e_dist_normal_mean"]
        print(fmt.format(r["cell"], str(r["agents"]), f"{r['reached']}/{r['normal_agents']}",
                         str(r["collisions_obstacle"]), str(r["collisions_agent"]),
                         f"{e:.3f}" if isinstance(e, (int, float)) else "-", r["e_dist_bound"],
                         f"{r['min_agent_distance_m']:.2f}"
                         if isinstance(r["min_agent_distance_m"], (int, float)) else "-",
                         str(r["plan_failures"]), f"{r['wall_s']:.0f}",
                         "pass" if r["pass"] else "MISS: " + "; ".join(r["misses"])))
    passed = sum(r["pass"] for r in results)
    print(f"bench_quality: {passed}/{len(results)} cells met every target; runs in {args.out}")
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())
