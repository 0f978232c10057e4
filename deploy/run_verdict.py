#!/usr/bin/env python3
"""run_verdict.py: run.sh's last step. Judges a finished run from what run.sh saw (every
process's exit, who stopped it, the faults) and from the run folder (result.json, run.db),
then writes processes.json and rewrites result.json with "valid", "invalid_reasons",
"exit_code" and "faults". Prints the exit code run.sh is to return (docs/deploy.md, "run.sh
exit codes").

Not meant to be called by hand; run.sh passes:
  run_verdict.py verdict --out DIR --processes TSV --faults TSV --ended-by WHY
                 --record 0|1 --wall-timeout S --external IDS
"""

import argparse
import json
import os
import signal
import sqlite3
import sys

# run.sh's exit codes; docs/deploy.md lists them with what leads to each.
EXIT_COMPLETED = 0
EXIT_BAD_INPUT = 2
EXIT_FAILED = 3
EXIT_PROCESS_DIED = 4
EXIT_VESSEL_LOST = 5
EXIT_DATA_LOST = 6
EXIT_INTERRUPTED = 130
# When several apply, the first of this order is returned (all are in invalid_reasons).
PRECEDENCE = (EXIT_INTERRUPTED, EXIT_BAD_INPUT, EXIT_FAILED, EXIT_DATA_LOST, EXIT_PROCESS_DIED, EXIT_VESSEL_LOST)

COMPLETED_OUTCOMES = ("captured", "escaped", "timeout", "all_collided")
WORLD_BAD_INPUT = 2
WORLD_VANISHED = 3  # agents' and the coordinator's exit code when the world went away
RECORDER_LOST_DATA = 3


def describe_exit(code):
    """'exit code 1' or 'signal 9 (SIGKILL)' from a shell-style status (128 + N for signal N)."""
    code = int(code)
    if code > 128:
        try:
            return f"signal {code - 128} ({signal.Signals(code - 128).name})"
        except ValueError:
            return f"signal {code - 128}"
    return f"exit code {code}"


def db_ticks(out_dir):
    """(newest run_status tick, whether a finished row is there, whether the recorder closed
    the log) of DIR/run.db; None if there is no readable log."""
    path = os.path.join(out_dir, "run.db")
    if not os.path.isfile(path):
        return None
    try:
        con = sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=5)
        try:
            last, finished = con.execute("SELECT max(tick), max(finished) FROM run_status").fetchone()
            closed = con.execute("SELECT count(*) FROM meta WHERE key = 'finished_wall_ns'").fetchone()[0] > 0
        finally:
            con.close()
    except sqlite3.Error:
        return None
    return last, bool(finished), closed


def first_command_ticks(out_dir, vessel_ids):
    """{vessel id: the first tick of its commands in DIR/run.db (None: it has none)}, or None
    when the log has no command table (a build that recorded none)."""
    path = os.path.join(out_dir, "run.db")
    try:
        con = sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=5)
        try:
            return {v: con.execute("SELECT min(tick) FROM vessel_command WHERE vessel_id = ?", (v,)).fetchone()[0]
                    for v in vessel_ids}
        finally:
            con.close()
    except sqlite3.Error:
        return None


def at_tick(out_dir):
    ticks = db_ticks(out_dir)
    return f" at tick {ticks[0]}" if ticks and ticks[0] is not None else ""


def read_processes(path):
    """label -> dict from run.sh's TSV: label, pid, namespace pid, exit code, stopped_by
    (-, TERM or KILL: what run.sh sent before it exited), ended_early (1: before the world
    ended), restarts."""
    procs = {}
    with open(path) as f:
        for line in f:
            label, pid, ns_pid, code, stopped_by, early, restarts = line.rstrip("\n").split("\t")
            procs[label] = {"pid": int(pid) if pid else None, "namespace_pid": int(ns_pid),
                            "exit_code": int(code), "stopped_by": None if stopped_by == "-" else stopped_by,
                            "ended_early": early == "1", "restarts": int(restarts)}
    return procs


def tick_at(out_dir, epoch_s):
    """The newest run_status tick the recorder had received by wall time epoch_s, or None."""
    path = os.path.join(out_dir, "run.db")
    if not os.path.isfile(path):
        return None
    try:
        con = sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=5)
        try:
            return con.execute("SELECT max(tick) FROM run_status WHERE recv_wall_ns <= ?",
                               (int(epoch_s * 1e9),)).fetchone()[0]
        finally:
            con.close()
    except sqlite3.Error:
        return None


def read_faults(path, out_dir):
    """run.sh's fault lines: process, exit code, wall clock (s since the epoch), wall time
    since the run's start (s), action."""
    faults = []
    with open(path) as f:
        for line in f:
            label, code, epoch, wall, action = line.rstrip("\n").split("\t")
            fault = {"process": label, "exit": describe_exit(code), "exit_code": int(code)}
            tick = tick_at(out_dir, float(epoch))
            if tick is not None:
                fault["tick"] = tick
            fault["wall_time_s"] = float(wall)
            fault["action"] = action
            faults.append(fault)
    return faults


def read_takeover(out_dir, procs):
    """The standby coordinator's standby.json (docs/deploy.md, "Hot-standby coordinator"),
    summed up for result.json's "coordinator_takeover"; None without a standby."""
    if "standby_coordinator" not in procs:
        return None
    try:
        with open(os.path.join(out_dir, "standby.json")) as f:
            s = json.load(f)
    except (OSError, ValueError):
        return {"took_over": False, "seamless": False, "why_not_seamless": "no readable standby.json"}
    summary = {"took_over": s["took_over"], "seamless": s["seamless"], "in_step": s["in_step"],
               "compared_ticks": s["compared_ticks"], "mismatches": s["mismatches"],
               "longest_assignment_gap_ticks": s["longest_assignment_gap"]["ticks"],
               "longest_assignment_gap_wall_s": round(s["longest_assignment_gap"]["wall_s"], 3)}
    if s["took_over"]:
        t = s["takeover"]
        summary.update({"tick": t["tick"], "sim_time_s": t["sim_time_s"], "wall_time_s": t["wall_clock_s"],
                        "primary_gone_seen_after_s": round(t["primary_gone_seen_after_s"], 3)})
    why = []
    if not s["in_step"]:
        why.append(f"the standby was not in step (first tick {s['first_tick']}, {s['skipped_ticks']} skipped)")
    if s["mismatches"]:
        why.append(f"{s['mismatches']} output(s) differed from the primary's, first at tick {s['first_mismatch_tick']}")
    if s["longest_assignment_gap"]["ticks"] > 1:
        why.append(f"{s['longest_assignment_gap']['ticks'] - 1} tick(s) without an assignment")
    summary["why_not_seamless"] = "; ".join(why) if s["took_over"] else "no take-over"
    if s["seamless"] or not s["took_over"]:
        summary.pop("why_not_seamless")
    return summary


def verdict(a):
    procs = read_processes(a.processes)
    faults = read_faults(a.faults, a.out)
    external = {int(i) for i in a.external.split(",") if i}
    result_path = os.path.join(a.out, "result.json")
    try:
        with open(result_path) as f:
            result = json.load(f)
    except (OSError, ValueError):
        result = None

    reasons = []  # (exit code, text)
    world = procs.get("world")
    if a.ended_by == "interrupted":
        reasons.append((EXIT_INTERRUPTED, "interrupted: run.sh got SIGINT or SIGTERM and stopped the run"))

    # The run's outcome: the world's result, unless run.sh ended the run for a fault.
    stop_note = {
        "wall-clock-timeout": f"wall-clock timeout: the run took more than run.sh --timeout {a.wall_timeout} s",
        "recorder-gone": "usv_recorder ended during the run ({how}); the run was stopped{tick}: its log is incomplete",
        "coordinator-gone": "usv_coordinator kept dying ({how}) after {n} restart(s): the run was stopped{tick}",
    }
    if result is None:
        if world is None:
            why = "usv_world never started"
        elif world["stopped_by"] is None and world["exit_code"] == WORLD_BAD_INPUT:
            why = "usv_world refused its input (exit code 2; its message is in world.log)"
            reasons.append((EXIT_BAD_INPUT, why))
        elif world["stopped_by"] is None and world["exit_code"] != 0:
            why = f"usv_world died ({describe_exit(world['exit_code'])}){at_tick(a.out)} without writing a result"
        else:
            why = (f"usv_world wrote no result ({describe_exit(world['exit_code'])}"
                   f"{', stopped by run.sh' if world['stopped_by'] else ''}){at_tick(a.out)}")
        result = {"outcome": "failed", "failure": why}
    if a.ended_by in stop_note:
        label = "recorder" if a.ended_by == "recorder-gone" else "coordinator"
        p = procs.get(label, {"exit_code": 0, "restarts": 0})
        note = stop_note[a.ended_by].format(how=describe_exit(p["exit_code"]), tick=at_tick(a.out), n=p["restarts"])
        world_said = result.get("failure")
        result["outcome"] = "failed"
        result["failure"] = note + (f" (the world: {world_said})" if world_said else "")

    outcome = result.get("outcome")
    if outcome not in COMPLETED_OUTCOMES:
        code = EXIT_DATA_LOST if a.ended_by == "recorder-gone" else EXIT_FAILED
        if a.ended_by != "interrupted":
            lost = ", ".join(f"vessel {l.get('id')} ({l.get('reason')})" for l in result.get("lost_vessels", []))
            why = result.get("failure") or (f"the world gave no reason; lost: {lost}" if lost else "the world gave no reason")
            reasons.append((code, f"outcome {outcome}: {why}"))
    elif world and world["exit_code"] not in (0,) and world["stopped_by"] is None:
        reasons.append((EXIT_PROCESS_DIED, f"usv_world ended with {describe_exit(world['exit_code'])} after writing "
                                           f"a completed result ({outcome})"))

    world_died = world is not None and world["stopped_by"] is None and world["exit_code"] not in (0, 3)
    takeover = read_takeover(a.out, procs)
    if takeover is not None:
        result["coordinator_takeover"] = takeover
    for label, p in procs.items():
        if label in ("world", "viewer"):
            continue
        if p["restarts"]:
            reasons.append((EXIT_PROCESS_DIED, f"usv_{label} died {p['restarts']} time(s) and was restarted: "
                                               "not the undisturbed run"))
        if p["stopped_by"] is not None or p["exit_code"] == 0:
            continue
        if label == "recorder":
            if a.ended_by == "recorder-gone":
                continue
            what = ("lost data (exit code 3)" if p["exit_code"] == RECORDER_LOST_DATA
                    else f"ended with {describe_exit(p['exit_code'])}")
            reasons.append((EXIT_DATA_LOST, f"usv_recorder {what}"))
        elif p["exit_code"] == WORLD_VANISHED and world_died:
            continue  # a consequence of the world's death, already the reason
        elif label == "coordinator" and takeover is not None and takeover["took_over"]:
            # The standby computed the same hunt and took over: the run is the undisturbed
            # one when nothing differed and no tick went without an assignment.
            if not takeover["seamless"]:
                reasons.append((EXIT_PROCESS_DIED, f"usv_coordinator ended with {describe_exit(p['exit_code'])}; "
                                                   f"the standby took over, not seamlessly: {takeover['why_not_seamless']}"))
        else:
            when = "during the run" if p["ended_early"] else "after the run"
            reasons.append((EXIT_PROCESS_DIED, f"{label} ended {when} with {describe_exit(p['exit_code'])}, "
                                               "not stopped by run.sh"))

    for lost in result.get("lost_vessels", []) if outcome in COMPLETED_OUTCOMES else []:
        vid, why, t = lost.get("id"), lost.get("reason", "?"), lost.get("sim_time_s")
        agent = procs.get(f"agent_{vid}")
        # One entry per vessel (result.json): the first loss, and how often it was lost.
        times = lost.get("times_lost", 1)
        head = f"vessel {vid} lost ({why}) at {t} s" + (f", {times} times in all" if times > 1 else "")
        if vid in external or agent is None:
            reasons.append((EXIT_VESSEL_LOST, f"{head}: an external vessel (its bridge is not run.sh's)"))
        elif agent["stopped_by"] is None and agent["exit_code"] != 0:
            reasons.append((EXIT_PROCESS_DIED, f"{head}: its agent ended with {describe_exit(agent['exit_code'])}, "
                                               "not stopped by run.sh"))
        else:
            reasons.append((EXIT_VESSEL_LOST, f"{head}, yet its agent ran to the end"))

    if a.record == "1" and a.ended_by != "recorder-gone":
        ticks = db_ticks(a.out)
        if ticks is None:
            reasons.append((EXIT_DATA_LOST, "no readable run.db"))
        else:
            last, finished, closed = ticks
            ran = result.get("ticks")
            if outcome in COMPLETED_OUTCOMES and isinstance(ran, int) and (last is None or last < ran):
                reasons.append((EXIT_DATA_LOST, f"run.db is short: run_status up to tick {last}, the world ran {ran}"))
            elif outcome in COMPLETED_OUTCOMES and not finished:
                reasons.append((EXIT_DATA_LOST, "run.db has no final run_status (finished) row"))
            if not closed:
                reasons.append((EXIT_DATA_LOST, "usv_recorder did not close run.db (no meta finished_wall_ns)"))
            # Lock-step: run.sh's agents answer tick 0 only once the recorder's command reader has
            # matched (usv_agent --expect-recorder), so the log holds every agent's commands from
            # tick 0; a later first tick means the recorder missed some (commands are volatile).
            agents = sorted(int(label[len("agent_"):]) for label in procs if label.startswith("agent_"))
            firsts = first_command_ticks(a.out, agents) if result.get("time_mode") == "lockstep" else None
            for vid, first in sorted((firsts or {}).items()):
                if first is not None and first > 0:
                    reasons.append((EXIT_DATA_LOST, f"run.db misses vessel {vid}'s commands before tick {first} "
                                                    "(the recorder matched its agent's command writer late)"))

    codes = {c for c, _ in reasons}
    exit_code = next((c for c in PRECEDENCE if c in codes), EXIT_COMPLETED)
    result["valid"] = exit_code == EXIT_COMPLETED
    result["invalid_reasons"] = [text for _, text in reasons]
    result["exit_code"] = exit_code
    result["faults"] = faults
    tmp = result_path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    os.replace(tmp, result_path)

    listing = {}
    for label, p in procs.items():
        entry = {"pid": p["pid"] if p["pid"] is not None else p["namespace_pid"]}
        if p["pid"] is None:
            entry["host_pid_known"] = False
        elif p["pid"] != p["namespace_pid"]:
            entry["namespace_pid"] = p["namespace_pid"]
        entry["exit_code"] = p["exit_code"]
        entry["stopped_by_run_sh"] = p["stopped_by"]
        if p["restarts"]:
            entry["restarts"] = p["restarts"]
        listing[label] = entry
    with open(os.path.join(a.out, "processes.json"), "w") as f:
        json.dump(listing, f, indent=2)
        f.write("\n")
    for _, text in reasons:
        print(f"run: invalid: {text}", file=sys.stderr)
    print(exit_code, result.get("outcome"))  # for run.sh: no second interpreter start (0.2 s here)


def main():
    p = argparse.ArgumentParser(prog="run_verdict.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mode", choices=["verdict"])
    p.add_argument("--out", required=True)
    p.add_argument("--processes", required=True)
    p.add_argument("--faults", required=True)
    p.add_argument("--ended-by", required=True,
                   choices=["finished", "world-gone", "interrupted", "wall-clock-timeout", "recorder-gone",
                            "coordinator-gone"])
    p.add_argument("--record", choices=["0", "1"], required=True)
    p.add_argument("--wall-timeout", required=True)
    p.add_argument("--external", default="")
    verdict(p.parse_args())


if __name__ == "__main__":
    main()
