#!/usr/bin/env python3
"""Runs K seeded trials per strategy, each a real multi-process lock-step run (deploy/run.sh),
with random USV start positions shared by every strategy of a trial, and summarises them.

Writes into --out: trials.csv (one row per run), summary.json and summary.md (per strategy),
and trials/<strategy>-<k>/ (each run's folder, as run.sh writes it)."""

import argparse
import csv
import json
import math
import os
import random
import shutil
import statistics
import subprocess
import sys
import time

import yaml

DEPLOY_DIR = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.dirname(DEPLOY_DIR)
STRATEGIES = ("paper", "approaching", "apf")


def parse_args():
    p = argparse.ArgumentParser(prog="experiment.sh", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenario", required=True, help="base scenario YAML")
    p.add_argument("--trials", type=int, required=True, help="trials per strategy (1..1000)")
    p.add_argument("--strategies", default="paper,approaching,apf",
                   help="comma-separated, of: " + ", ".join(STRATEGIES) + " (default: all)")
    p.add_argument("--out", required=True, help="experiment folder")
    p.add_argument("--seed", type=int, default=None, help="experiment seed (default: the scenario's)")
    p.add_argument("--usvs", type=int, default=None, help="number of USVs (default: the scenario's)")
    p.add_argument("--min-start-distance", type=float, default=200.0,
                   help="least distance from a USV's random start to the target, m (default 200)")
    p.add_argument("--max-start-distance", type=float, default=400.0,
                   help="largest distance from a USV's random start to the target, m (default 400)")
    p.add_argument("--jobs", type=int, default=1, help="runs at once (default 1; each run is 2 + N processes)")
    a = p.parse_args()
    errors = []
    if not 1 <= a.trials <= 1000:
        errors.append("--trials must be in [1, 1000]")
    strategies = [s.strip() for s in a.strategies.split(",") if s.strip()]
    bad = [s for s in strategies if s not in STRATEGIES]
    if bad or not strategies:
        errors.append(f"--strategies: unknown {', '.join(bad) or '(none given)'}; allowed: {', '.join(STRATEGIES)}")
    if a.usvs is not None and not 1 <= a.usvs <= 64:
        errors.append("--usvs must be in [1, 64]")
    if not 0 <= a.min_start_distance < a.max_start_distance:
        errors.append("--min-start-distance must be >= 0 and below --max-start-distance")
    if not 1 <= a.jobs <= 8:
        errors.append("--jobs must be in [1, 8]")
    if not os.path.isfile(a.scenario):
        errors.append(f"--scenario: no file '{a.scenario}'")
    if errors:
        p.error("; ".join(errors))
    a.strategies = strategies
    return a


def check_scenario(path, bin_dir):
    """None when the scenario loads, else the loader's message."""
    r = subprocess.run([os.path.join(bin_dir, "usv_scenario"), "--scenario", path], capture_output=True, text=True)
    return None if r.returncode == 0 else (r.stderr.strip() or r.stdout.strip())


def random_starts(base, n, rng, lo, hi):
    """n start poses in [lo, hi] of the target, inside the bounds, 30 m or more apart."""
    (x0, y0), (x1, y1) = base["map"]["bounds"]["min"], base["map"]["bounds"]["max"]
    tx, ty = base["target"]["start"]
    starts = []
    while len(starts) < n:
        r, a = rng.uniform(lo, hi), rng.uniform(-math.pi, math.pi)
        x, y = tx + r * math.cos(a), ty + r * math.sin(a)
        if not (x0 + 20 < x < x1 - 20 and y0 + 20 < y < y1 - 20):
            continue
        if any(math.hypot(x - sx, y - sy) < 30 for sx, sy, _ in starts):
            continue
        heading = math.degrees(math.atan2(ty - y, tx - x)) + rng.uniform(-60, 60)
        starts.append((round(x, 2), round(y, 2), round((heading + 180) % 360 - 180, 1)))
    return starts


def trial_scenario(base, trial, seed, n, args, bin_dir, folder):
    """The scenario of one trial (free-water starts drawn from the trial's own seed)."""
    rng = random.Random(seed * 1000003 + trial)
    for _ in range(200):
        s = json.loads(json.dumps(base))
        s["seed"] = seed * 1000003 + trial
        s["vessels"] = [{"id": i + 1, "start": [x, y], "heading_deg": h}
                        for i, (x, y, h) in enumerate(random_starts(base, n, rng, args.min_start_distance,
                                                                    args.max_start_distance))]
        path = os.path.join(folder, f"trial-{trial}.yaml")
        with open(path, "w") as f:
            yaml.safe_dump(s, f, sort_keys=False)
        if check_scenario(path, bin_dir) is None:
            return s
    sys.exit(f"experiment: no free-water start positions found for trial {trial} after 200 draws")


def run_one(scenario_path, run_dir, bin_dir):
    env = dict(os.environ)
    env["BUILD_DIR"] = os.path.dirname(bin_dir)
    with open(os.path.join(os.path.dirname(run_dir), os.path.basename(run_dir) + ".out"), "w") as log:
        return subprocess.Popen([os.path.join(DEPLOY_DIR, "run.sh"), scenario_path, "--out", run_dir],
                                stdout=log, stderr=subprocess.STDOUT, env=env)


def row_of(trial, strategy, scenario, run_dir):
    try:
        with open(os.path.join(run_dir, "result.json")) as f:
            r = json.load(f)
    except (OSError, ValueError):
        r = {"outcome": "failed"}
    vessels = r.get("vessels", [])
    return {
        "trial": trial, "strategy": strategy, "seed": scenario["seed"], "outcome": r.get("outcome", "failed"),
        "capture_time_s": r.get("capture_time_s"), "sim_time_s": r.get("sim_time_s"),
        "wall_time_s": r.get("wall_time_s"), "collisions": r.get("collisions", 0),
        "min_usv_target_m": r.get("min_vessel_target_distance_m"), "min_usv_usv_m": r.get("min_vessel_vessel_distance_m"),
        "total_path_length_m": round(sum(v.get("path_length_m", 0.0) for v in vessels), 2),
        "lost_vessels": len(r.get("lost_vessels", [])), "run_dir": os.path.relpath(run_dir),
    }


def progress(done, total, started, current):
    elapsed = time.monotonic() - started
    eta = elapsed / done * (total - done) if done else float("nan")
    width = 30
    bar = "#" * int(width * done / total) + "-" * (width - int(width * done / total))
    eta_text = "--:--" if math.isnan(eta) else f"{int(eta // 60):02d}:{int(eta % 60):02d}"
    sys.stderr.write(f"\r[{bar}] {done}/{total}  elapsed {int(elapsed // 60):02d}:{int(elapsed % 60):02d}"
                     f"  ETA {eta_text}  {current:<28}")
    sys.stderr.flush()


def summarise(rows, strategies):
    # Each strategy's own median is taken over the trials it captured, so a strategy that
    # also captures the hard trials is penalised for it; the paired median compares the
    # strategies on the trials that every one of them captured.
    captured_by = {s: {r["trial"] for r in rows if r["strategy"] == s and r["outcome"] == "captured"}
                   for s in strategies}
    common = set.intersection(*captured_by.values()) if captured_by else set()
    summary = {}
    for s in strategies:
        mine = [r for r in rows if r["strategy"] == s]
        captured = [r for r in mine if r["outcome"] == "captured"]
        times = [r["capture_time_s"] for r in captured if r["capture_time_s"] is not None]
        finite = lambda key: [r[key] for r in mine if r[key] is not None]
        summary[s] = {
            "trials": len(mine),
            "captured": len(captured),
            "capture_rate": round(len(captured) / len(mine), 4) if mine else None,
            "median_capture_time_s": round(statistics.median(times), 2) if times else None,
            "mean_capture_time_s": round(statistics.mean(times), 2) if times else None,
            "trials_all_captured": len(common),
            "median_capture_time_all_captured_s": (
                round(statistics.median(r["capture_time_s"] for r in captured if r["trial"] in common), 2)
                if common else None),
            "escapes": sum(r["outcome"] == "escaped" for r in mine),
            "timeouts": sum(r["outcome"] == "timeout" for r in mine),
            "failed": sum(r["outcome"] == "failed" for r in mine),
            "collisions": sum(int(r["collisions"] or 0) for r in mine),
            "min_usv_target_m": round(min(finite("min_usv_target_m")), 2) if finite("min_usv_target_m") else None,
            "min_usv_usv_m": round(min(finite("min_usv_usv_m")), 2) if finite("min_usv_usv_m") else None,
            "mean_total_path_length_m": round(statistics.mean(finite("total_path_length_m")), 1) if mine else None,
        }
    return summary


def markdown(summary, args, wall_s):
    head = ["strategy", "trials", "captured", "capture rate", "median capture time (s)", "mean capture time (s)",
            "median on trials all captured (s)", "escapes", "timeouts", "failed", "collisions", "min USV-target (m)", "min USV-USV (m)",
            "mean total path (m)"]
    keys = ["trials", "captured", "capture_rate", "median_capture_time_s", "mean_capture_time_s",
            "median_capture_time_all_captured_s", "escapes",
            "timeouts", "failed", "collisions", "min_usv_target_m", "min_usv_usv_m", "mean_total_path_length_m"]
    def fmt(key, v):
        if v is None:
            return "-"
        return f"{100 * v:.0f}%" if key == "capture_rate" else str(v)
    lines = [f"# Experiment: {os.path.basename(args.scenario)}", "",
             f"{args.trials} trials per strategy, seed {args.seed}, {args.usvs} USVs, random starts "
             f"{args.min_start_distance:g}-{args.max_start_distance:g} m from the target; "
             f"the same starts for every strategy of a trial. Wall time {wall_s:.0f} s.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s, row in summary.items():
        lines.append("| " + " | ".join([s] + [fmt(k, row[k]) for k in keys]) + " |")
    common = next(iter(summary.values()))["trials_all_captured"] if summary else 0
    lines += ["", f"Median capture time is over each strategy's own captures; the column beside it is over "
              f"the {common} trials that every strategy captured."]
    return "\n".join(lines) + "\n"


def main():
    args = parse_args()
    bin_dir = os.path.join(os.environ.get("BUILD_DIR", os.path.join(SOURCE_DIR, "build")), "bin")
    problem = check_scenario(args.scenario, bin_dir)
    if problem:
        sys.exit(f"experiment: {problem}")
    with open(args.scenario) as f:
        base = yaml.safe_load(f)
    args.seed = base.get("seed", 0) if args.seed is None else args.seed
    args.usvs = len(base["vessels"]) if args.usvs is None else args.usvs
    os.makedirs(os.path.join(args.out, "trials"), exist_ok=True)
    scenario_dir = os.path.join(args.out, "scenarios")
    os.makedirs(scenario_dir, exist_ok=True)

    jobs = []
    for trial in range(args.trials):
        scenario = trial_scenario(base, trial, args.seed, args.usvs, args, bin_dir, scenario_dir)
        for strategy in args.strategies:
            s = json.loads(json.dumps(scenario))
            s.setdefault("hunt", {})["strategy"] = strategy
            path = os.path.join(scenario_dir, f"{strategy}-{trial}.yaml")
            with open(path, "w") as f:
                yaml.safe_dump(s, f, sort_keys=False)
            jobs.append((trial, strategy, s, path, os.path.abspath(os.path.join(args.out, "trials", f"{strategy}-{trial}"))))

    started = time.monotonic()
    rows, running, pending = [], [], list(jobs)
    progress(0, len(jobs), started, "")
    while pending or running:
        while pending and len(running) < args.jobs:
            job = pending.pop(0)
            shutil.rmtree(job[4], ignore_errors=True)
            running.append((job, run_one(job[3], job[4], bin_dir)))
        time.sleep(0.2)
        for entry in list(running):
            job, proc = entry
            if proc.poll() is None:
                continue
            running.remove(entry)
            rows.append(row_of(job[0], job[1], job[2], job[4]))
            progress(len(rows), len(jobs), started, f"{job[1]} trial {job[0]}: {rows[-1]['outcome']}")
    sys.stderr.write("\n")
    wall = time.monotonic() - started

    rows.sort(key=lambda r: (r["trial"], args.strategies.index(r["strategy"])))
    with open(os.path.join(args.out, "trials.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    summary = summarise(rows, args.strategies)
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump({"scenario": args.scenario, "trials": args.trials, "seed": args.seed, "usvs": args.usvs,
                   "wall_time_s": round(wall, 1), "strategies": summary}, f, indent=2)
    text = markdown(summary, args, wall)
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
