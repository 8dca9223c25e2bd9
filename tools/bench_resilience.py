#!/usr/bin/env python3
"""flip bench resilience: smoke20 under a grid of packet loss and latency, independent and bursty.

Every cell is a real multi-process flight of scenarios/smoke20.yaml (flip_launch run) with the
network default link overridden: loss L (independent; or bursty: a Gilbert-Elliott chain with mean
burst length 4 datagrams whose long-run loss is L) and a one-way latency D on every link between
agents (the world's links stay unimpaired: docs/scenario_format.md). A cell passes when the run
exits 0, every normal agent reaches its goal and nothing collides; e_dist_normal_mean is reported.

usage: tools/bench_resilience.py [--loss 0,10,30,50] [--latency 0,100,200,500]
                                 [--kinds independent,bursty] [--out DIR]
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("FLIP_BUILD_DIR", os.path.join(ROOT, "build"))
BURST_EXIT = 0.25  # mean burst of 4 datagrams


def link_override(loss_pct, latency_ms, kind):
    loss = loss_pct / 100.0
    fields = [f"latency_ms: {latency_ms}"]
    if kind == "bursty" and loss > 0:
        # Long-run loss of the two-state chain with loss_in_bad 1: enter / (enter + exit).
        enter = loss * BURST_EXIT / (1.0 - loss)
        fields.append(f"gilbert_elliott: {{p_good_to_bad: {enter:.6f}, p_bad_to_good: "
                      f"{BURST_EXIT}, loss_in_bad: 1}}")
    else:
        fields.append(f"loss: {loss}")
    return "network.default={" + ", ".join(fields) + "}"


def fly(run_dir, override, timeout):
    launch = os.path.join(BUILD, "tools", "flip_launch")
    scenario = os.path.join(ROOT, "scenarios", "smoke20.yaml")
    t0 = time.monotonic()
    with open(run_dir + ".launch.log", "w") as out:
        proc = subprocess.Popen([launch, "run", scenario, "--out", run_dir, "--quiet", "--set",
                                 override], stdout=out, stderr=subprocess.STDOUT,
                                start_new_session=True)
        try:
            code = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 15)  # the launcher's own group: it tears its run down
            code = proc.wait()
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        summary = {}
    return code, time.monotonic() - t0, summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--loss", default="0,10,30,50", help="loss percentages")
    parser.add_argument("--latency", default="0,100,200,500", help="one-way latencies, ms")
    parser.add_argument("--kinds", default="independent,bursty")
    parser.add_argument("--out", default=os.path.join(ROOT, "runs",
                                                      "resilience-" + time.strftime("%Y%m%d-%H%M%S")))
    parser.add_argument("--timeout", type=float, default=400.0, help="wall seconds per flight")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    cells = []
    for kind in args.kinds.split(","):
        for loss in (int(x) for x in args.loss.split(",")):
            for latency in (int(x) for x in args.latency.split(",")):
                if kind == "bursty" and loss == 0:
                    continue  # the same cell as independent
                cells.append((kind, loss, latency))
    rows = []
    for kind, loss, latency in cells:
        name = f"{kind}_loss{loss}_lat{latency}"
        code, wall, s = fly(os.path.join(args.out, name), link_override(loss, latency, kind),
                            args.timeout)
        collisions = (s.get("collisions_agent") or 0) + (s.get("collisions_obstacle") or 0)
        ok = code == 0 and s.get("agents_reached_goal") == s.get("normal_agents") and \
            collisions == 0
        row = {"kind": kind, "loss_pct": loss, "latency_ms": latency, "exit": code,
               "reached": s.get("agents_reached_goal"), "normal": s.get("normal_agents"),
               "collisions": collisions, "e_dist_normal_mean": s.get("e_dist_normal_mean"),
               "messages_dropped": s.get("messages_dropped"), "wall_s": round(wall, 1),
               "pass": ok}
        print(json.dumps(row), flush=True)
        rows.append(row)
    print(f"\n| kind | loss | latency | exit | reached | collisions | e_dist | pass |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        e = r["e_dist_normal_mean"]
        print(f"| {r['kind']} | {r['loss_pct']} % | {r['latency_ms']} ms | {r['exit']} | "
              f"{r['reached']}/{r['normal']} | {r['collisions']} | "
              f"{'-' if e is None else f'{e:.3f}'} | {'yes' if r['pass'] else 'NO'} |")
    passed = sum(r["pass"] for r in rows)
    print(f"\nbench_resilience: {passed}/{len(rows)} cells passed; runs in {args.out}")
    return 0 if passed == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
