#!/usr/bin/env python3
"""Runs K seeded trials per strategy, each a real multi-process lock-step run (deploy/run.sh),
with random USV start positions shared by every strategy of a trial, and summarises them.

A run that run.sh calls invalid (exit code not 0, or result.json "valid": false: a process
crashed, a vessel was lost that nobody killed, data lost, the run failed) is played again, up
to twice; a trial still invalid then is counted in its own column ("invalid"), never as an
escape, timeout or capture of its strategy: rates and medians are over the valid trials. A run
whose USVs all collided (outcome "all_collided") is valid: a hunt the strategy lost.

Writes into --out: trials.csv (one row per trial and strategy), summary.json and summary.md
(per strategy), trials/<strategy>-<k>/ (each run's folder, as run.sh writes it; an invalid
attempt is kept beside it as <strategy>-<k>.invalid-<n>/), done/<strategy>-<k>.json (the row
of a finished trial) and experiment.json (the arguments, for --resume).

An existing --out is refused unless --resume (play only the trials not yet finished, with the
same arguments: a stopped experiment continues and ends with the same summary) or --force
(delete it and start over). Ctrl-C stops the runs under way; their trials are played again
on --resume."""

import argparse
import csv
import signal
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
RERUNS = 2  # an invalid run is played again up to this many times
# The launcher of one run; another (same arguments, same run folder) only for tests.
RUN_SH = os.environ.get("USV_EXPERIMENT_RUN_SH", os.path.join(DEPLOY_DIR, "run.sh"))
# The arguments that make an experiment; --resume refuses others.
IDENTITY = ("scenario_text", "trials", "strategies", "seed", "usvs", "min_start_distance", "max_start_distance")


class UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, but a key given twice in one mapping is an error (PyYAML would
    silently keep the last one, the C++ loader the first)."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key '{key}' (first at line {seen[key] + 1})", key_node.start_mark)
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep)


def load_yaml(path):
    """The YAML file, or exit with its name, the line and what is wrong."""
    try:
        with open(path) as f:
            return yaml.load(f, Loader=UniqueKeyLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark else ""
        sys.exit(f"experiment: {path}{where}: {getattr(e, 'problem', None) or e}")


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
    p.add_argument("--secure", action="store_true",
                   help="every run with DDS-Security (run.sh --secure); one PKI for all runs, "
                        "in --pki DIR or OUT/pki (docs/security.md)")
    p.add_argument("--pki", default=None, help="with --secure: the PKI folder (default OUT/pki)")
    p.add_argument("--jobs", type=int, default=1, help="runs at once (default 1; each run is 2 + N processes)")
    again = p.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true",
                       help="continue the experiment in --out: play only the trials not yet finished")
    again.add_argument("--force", action="store_true", help="delete an existing --out and start over")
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


# run.sh flags every trial gets (--secure --pki DIR), set by main().
EXTRA_RUN_ARGS = []


def run_one(scenario_path, run_dir, bin_dir):
    env = dict(os.environ)
    env["BUILD_DIR"] = os.path.dirname(bin_dir)
    with open(run_dir + ".out", "w") as log:
        # Its own session: a Ctrl-C meant for the experiment reaches the runs only through it.
        return subprocess.Popen([RUN_SH, scenario_path, "--out", run_dir] + EXTRA_RUN_ARGS,
                                stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)


def judged(run_dir, exit_code):
    """(valid, the run's result.json or {}, why not valid)."""
    try:
        with open(os.path.join(run_dir, "result.json")) as f:
            r = json.load(f)
    except (OSError, ValueError):
        return False, {}, [f"run.sh exited {exit_code} and left no readable result.json"]
    reasons = list(r.get("invalid_reasons", []))
    if exit_code != 0 and not reasons:
        reasons = [f"run.sh exited {exit_code}"]
    return exit_code == 0 and r.get("valid") is True, r, reasons


COLLISION_KINDS = ("vessel-obstacle", "vessel-vessel", "vessel-target", "target-obstacle")
# The vessels' own collisions count against a strategy; the target running aground does not.
STRATEGY_KINDS = ("vessel-obstacle", "vessel-vessel", "vessel-target")


def collisions_by_kind(r):
    """{kind: events} of a result.json; from its collision_events when it predates
    collisions_by_kind (a vessel-vessel contact is two events, one per vessel)."""
    if isinstance(r.get("collisions_by_kind"), dict):
        return {k: int(r["collisions_by_kind"].get(k, 0)) for k in COLLISION_KINDS}
    events = r.get("collision_events", [])
    return {k: sum(e.get("kind") == k for e in events) for k in COLLISION_KINDS}


def column(kind):
    return "collisions_" + kind.replace("-", "_")


def row_of(trial, strategy, scenario, run_dir, r, valid, reasons, attempts, exit_code):
    vessels = r.get("vessels", [])
    kinds = collisions_by_kind(r)
    return {
        "trial": trial, "strategy": strategy, "seed": scenario["seed"], "valid": valid,
        "outcome": r.get("outcome", "failed"),
        "capture_time_s": r.get("capture_time_s"), "sim_time_s": r.get("sim_time_s"),
        "wall_time_s": r.get("wall_time_s"), "collisions": r.get("collisions", 0),
        "strategy_collisions": sum(kinds[k] for k in STRATEGY_KINDS),
        **{column(k): kinds[k] for k in COLLISION_KINDS},
        "min_usv_target_m": r.get("min_vessel_target_distance_m"), "min_usv_usv_m": r.get("min_vessel_vessel_distance_m"),
        # The pair of USVs that came nearest and when (result.json "least_vessel_separation").
        "least_usv_usv_pair": "-".join(str(i) for i in (r.get("least_vessel_separation") or {}).get("vessel_ids", [])),
        "least_usv_usv_time_s": (r.get("least_vessel_separation") or {}).get("sim_time_s"),
        "total_path_length_m": round(sum(v.get("path_length_m", 0.0) for v in vessels), 2),
        "lost_vessels": len(r.get("lost_vessels", [])), "attempts": attempts, "exit_code": exit_code,
        "invalid_reasons": "; ".join(reasons) if not valid else "", "run_dir": os.path.relpath(run_dir),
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
    # Invalid trials count for no strategy: every figure but "invalid" is over the valid ones.
    captured_by = {s: {r["trial"] for r in rows if r["strategy"] == s and r["valid"] and r["outcome"] == "captured"}
                   for s in strategies}
    common = set.intersection(*captured_by.values()) if captured_by else set()
    summary = {}
    for s in strategies:
        everything = [r for r in rows if r["strategy"] == s]
        mine = [r for r in everything if r["valid"]]
        captured = [r for r in mine if r["outcome"] == "captured"]
        times = [r["capture_time_s"] for r in captured if r["capture_time_s"] is not None]
        finite = lambda key: [r[key] for r in mine if r[key] is not None]
        summary[s] = {
            "trials": len(everything),
            "valid_trials": len(mine),
            "invalid": len(everything) - len(mine),
            "reruns": sum(r["attempts"] - 1 for r in everything),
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
            # Every USV collided: a hunt the strategy lost, not an invalid trial.
            "all_collided": sum(r["outcome"] == "all_collided" for r in mine),
            "collisions": sum(int(r["collisions"] or 0) for r in mine),
            # A row written before the split (--resume of an older experiment) has only the total.
            "strategy_collisions": sum(int(r.get("strategy_collisions", r["collisions"]) or 0) for r in mine),
            "collisions_by_kind": {k: sum(int(r.get(column(k)) or 0) for r in mine) for k in COLLISION_KINDS},
            "min_usv_target_m": round(min(finite("min_usv_target_m")), 2) if finite("min_usv_target_m") else None,
            "min_usv_usv_m": round(min(finite("min_usv_usv_m")), 2) if finite("min_usv_usv_m") else None,
            "mean_total_path_length_m": round(statistics.mean(finite("total_path_length_m")), 1) if mine else None,
            "least_usv_usv": least_separation(mine),
        }
    return summary


def least_separation(rows):
    """The valid trial whose two USVs came nearest (hull to hull), with the pair and the time."""
    known = [r for r in rows if r.get("min_usv_usv_m") is not None]
    if not known:
        return None
    r = min(known, key=lambda r: (r["min_usv_usv_m"], r["trial"]))
    return {"distance_m": round(r["min_usv_usv_m"], 2), "trial": r["trial"],
            "vessels": r.get("least_usv_usv_pair") or None, "sim_time_s": r.get("least_usv_usv_time_s")}


def separation_floor_m(scenario_path):
    """Half of the scenario's hunt.min_vessel_separation_m (12 m when it does not set it)."""
    try:
        hunt = (load_yaml(scenario_path) or {}).get("hunt") or {}
        return 0.5 * float(hunt.get("min_vessel_separation_m", 12.0))
    except (SystemExit, TypeError, ValueError, AttributeError):
        return None


def markdown(summary, args, wall_s):
    head = ["strategy", "trials", "invalid", "captured", "capture rate", "median capture time (s)",
            "mean capture time (s)", "median on trials all captured (s)", "escapes", "timeouts", "all USVs collided",
            "strategy collisions", "collisions V-O / V-V / V-T / T-O",
            "min USV-target (m)", "min USV-USV (m)", "mean total path (m)"]
    keys = ["trials", "invalid", "captured", "capture_rate", "median_capture_time_s", "mean_capture_time_s",
            "median_capture_time_all_captured_s", "escapes",
            "timeouts", "all_collided", "strategy_collisions", "collisions_by_kind", "min_usv_target_m", "min_usv_usv_m",
            "mean_total_path_length_m"]
    def fmt(key, v):
        if v is None:
            return "-"
        if key == "collisions_by_kind":
            return " / ".join(str(v[k]) for k in COLLISION_KINDS)
        return f"{100 * v:.0f}%" if key == "capture_rate" else str(v)
    lines = [f"# Experiment: {os.path.basename(args.scenario)}", "",
             f"{args.trials} trials per strategy, seed {args.seed}, {args.usvs} USVs, random starts "
             f"{args.min_start_distance:g}-{args.max_start_distance:g} m from the target; "
             f"the same starts for every strategy of a trial. Wall time {wall_s:.0f} s.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s, row in summary.items():
        lines.append("| " + " | ".join([s] + [fmt(k, row[k]) for k in keys]) + " |")
    floor = separation_floor_m(args.scenario)
    lines += ["", "Least USV-USV hull distance over the valid trials"
              + (f" (the floor is half of min_vessel_separation_m: {floor:g} m)" if floor is not None else "") + ":"]
    for s, row in summary.items():
        least = row.get("least_usv_usv")
        if not least:
            lines.append(f"- {s}: -")
            continue
        where = f"trial {least['trial']}"
        if least.get("vessels"):
            where += f", USVs {least['vessels']}"
        if least.get("sim_time_s") is not None:
            where += f", t = {least['sim_time_s']:g} s"
        held = "" if floor is None else (" (floor held)" if least["distance_m"] >= floor else " (UNDER the floor)")
        lines.append(f"- {s}: {least['distance_m']} m ({where}){held}")
    common = next(iter(summary.values()))["trials_all_captured"] if summary else 0
    invalid = sum(row["invalid"] for row in summary.values())
    reruns = sum(row["reruns"] for row in summary.values())
    lines += ["", f"Median capture time is over each strategy's own captures; the column beside it is over "
              f"the {common} trials that every strategy captured. An invalid trial (run.sh exit code not 0: "
              f"a crash, a vessel lost that nobody killed, lost data, a failed run; played {RERUNS + 1} times) "
              f"counts for no strategy: capture rates are over the valid trials. Invalid: {invalid}; "
              f"runs played again: {reruns}.", "",
              "Collisions are events over the valid trials, by kind: V-O a USV hit an obstacle, V-V two USVs "
              "touched (one event for each, so two per contact), V-T a USV hit the target, T-O the target ran "
              "onto an obstacle. Strategy collisions are the USVs' own (V-O + V-V + V-T): the number of USVs "
              "the strategy lost to a collision; the target running aground is not counted against it."]
    return "\n".join(lines) + "\n"


def prepare_out(args):
    """Creates --out, or checks that it is this experiment's (--resume), or clears it (--force)."""
    with open(args.scenario) as f:
        identity = {"scenario_text": f.read(), "trials": args.trials, "strategies": args.strategies,
                    "seed": args.seed, "usvs": args.usvs, "min_start_distance": args.min_start_distance,
                    "max_start_distance": args.max_start_distance}
    record = os.path.join(args.out, "experiment.json")
    exists = os.path.isdir(args.out) and os.listdir(args.out)
    if exists and args.force:
        shutil.rmtree(args.out)
    elif exists and not args.resume:
        sys.exit(f"experiment: --out {args.out} exists and is not empty; add --resume to continue the "
                 "experiment in it, or --force to delete it and start over")
    elif exists:
        try:
            with open(record) as f:
                before = json.load(f)
        except (OSError, ValueError):
            sys.exit(f"experiment: --resume: {record} is missing or unreadable: {args.out} is not an experiment folder")
        changed = [k for k in IDENTITY if before.get(k) != identity[k]]
        if changed:
            sys.exit(f"experiment: --resume: {args.out} was started with other arguments "
                     f"({', '.join(changed)} differ); resume with the same ones, or use --force")
    elif args.resume:
        sys.exit(f"experiment: --resume: there is no experiment in {args.out} to resume")
    for sub in ("trials", "scenarios", "done"):
        os.makedirs(os.path.join(args.out, sub), exist_ok=True)
    with open(record + ".tmp", "w") as f:
        json.dump(identity, f, indent=2)
    os.replace(record + ".tmp", record)


def write_json_atomically(path, value):
    with open(path + ".tmp", "w") as f:
        json.dump(value, f, indent=2)
    os.replace(path + ".tmp", path)


class Interrupted(Exception):
    pass


def main():
    args = parse_args()
    bin_dir = os.path.join(os.environ.get("BUILD_DIR", os.path.join(SOURCE_DIR, "build")), "bin")
    problem = check_scenario(args.scenario, bin_dir)
    if problem:
        sys.exit(f"experiment: {problem}")
    base = load_yaml(args.scenario)
    args.seed = base.get("seed", 0) if args.seed is None else args.seed
    args.usvs = len(base["vessels"]) if args.usvs is None else args.usvs
    prepare_out(args)
    if args.pki and not args.secure:
        sys.exit("experiment: --pki goes with --secure")
    if args.secure:
        EXTRA_RUN_ARGS.extend(["--secure", "--pki", os.path.abspath(args.pki or os.path.join(args.out, "pki"))])
    scenario_dir = os.path.join(args.out, "scenarios")
    done_dir = os.path.join(args.out, "done")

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

    def done_file(job):
        return os.path.join(done_dir, f"{job[1]}-{job[0]}.json")

    rows = []
    for job in jobs:
        if os.path.isfile(done_file(job)):
            with open(done_file(job)) as f:
                rows.append(json.load(f))
    pending = [job for job in jobs if not os.path.isfile(done_file(job))]
    for job in pending:  # what an interrupted session left of an unfinished trial
        shutil.rmtree(job[4], ignore_errors=True)
        for n in range(1, RERUNS + 1):
            shutil.rmtree(f"{job[4]}.invalid-{n}", ignore_errors=True)
    if rows:
        sys.stderr.write(f"experiment: resuming: {len(rows)} of {len(jobs)} runs already done\n")

    def on_signal(signum, frame):
        raise Interrupted()
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    started = time.monotonic()
    running = []  # (job, attempt, process)
    total = len(jobs)
    try:
        progress(len(rows), total, started, "")
        attempts = {}
        while pending or running:
            while pending and len(running) < args.jobs:
                job = pending.pop(0)
                attempt = attempts.get(job[4], 0) + 1
                attempts[job[4]] = attempt
                running.append((job, attempt, run_one(job[3], job[4], bin_dir)))
            # Blocks until a run ends (no polling); the progress line is redrawn then.
            pid, wait_status = os.wait()
            for entry in list(running):
                job, attempt, proc = entry
                if proc.pid != pid:
                    continue
                running.remove(entry)
                proc.returncode = os.waitstatus_to_exitcode(wait_status)
                valid, result, reasons = judged(job[4], proc.returncode)
                if not valid and attempt <= RERUNS:
                    # Keep the invalid attempt for inspection, and play the trial again (a run
                    # that ended before run.sh made its folder leaves only its .out).
                    if os.path.exists(job[4]):
                        os.replace(job[4], f"{job[4]}.invalid-{attempt}")
                    if os.path.exists(job[4] + ".out"):
                        os.replace(job[4] + ".out", f"{job[4]}.invalid-{attempt}.out")
                    pending.insert(0, job)
                    sys.stderr.write(f"\nexperiment: {job[1]} trial {job[0]} invalid "
                                     f"({'; '.join(reasons)}); playing it again\n")
                    continue
                row = row_of(job[0], job[1], job[2], job[4], result, valid, reasons, attempt, proc.returncode)
                write_json_atomically(done_file(job), row)
                rows.append(row)
                progress(len(rows), total, started,
                         f"{job[1]} trial {job[0]}: {row['outcome'] if valid else 'invalid'}")
                break
    except Interrupted:
        for _, _, proc in running:
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        for _, _, proc in running:
            proc.wait()
        sys.stderr.write(f"\nexperiment: interrupted with {len(rows)} of {total} runs done; "
                         f"continue with the same arguments and --resume\n")
        sys.exit(130)
    sys.stderr.write("\n")
    wall = time.monotonic() - started

    rows.sort(key=lambda r: (r["trial"], args.strategies.index(r["strategy"])))
    with open(os.path.join(args.out, "trials.csv"), "w", newline="") as f:
        # Every row's columns (rows of an older experiment resumed may lack the newer ones).
        w = csv.DictWriter(f, fieldnames=list(dict.fromkeys(k for r in rows for k in r)), restval="")
        w.writeheader()
        w.writerows(rows)
    summary = summarise(rows, args.strategies)
    write_json_atomically(os.path.join(args.out, "summary.json"),
                          {"scenario": args.scenario, "trials": args.trials, "seed": args.seed, "usvs": args.usvs,
                           "wall_time_s": round(wall, 1), "strategies": summary})
    text = markdown(summary, args, wall)
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
