#!/usr/bin/env bash
# run.sh's verdict (deploy/run_verdict.py) on made-up run folders, no processes: each case
# gives the exit code and the reason that docs/deploy.md ("run.sh exit codes") promises.
source "$(dirname "$0")/lib.sh"
python3 - "$source_dir/deploy/run_verdict.py" "$scratch" <<'PY'
import json, os, sqlite3, subprocess, sys
verdict, scratch = sys.argv[1], sys.argv[2]
NORMAL = {"recorder": 0, "world": 0, "coordinator": 0, "agent_1": 0, "agent_2": 0}

def case(name, *, result=None, exits=None, stopped=(), restarts=None, db_ticks=100, finished=True, closed=True,
         ended_by="finished", faults=(), external="", first_commands=None):
    d = os.path.join(scratch, name)
    os.makedirs(d)
    if result is not None:
        json.dump(result, open(os.path.join(d, "result.json"), "w"))
    if db_ticks is not None:
        con = sqlite3.connect(os.path.join(d, "run.db"))
        con.execute("CREATE TABLE run_status (tick INTEGER, finished INTEGER, recv_wall_ns INTEGER)")
        con.execute("CREATE TABLE meta (key TEXT, value TEXT)")
        con.executemany("INSERT INTO run_status VALUES (?, ?, ?)",
                        [(t, int(finished and t == db_ticks), 1_000_000_000_000 + t * 10**7) for t in range(db_ticks + 1)])
        if closed:
            con.execute("INSERT INTO meta VALUES ('finished_wall_ns', '1')")
        if first_commands is not None:  # {vessel id: its first recorded command tick}
            con.execute("CREATE TABLE vessel_command (tick INTEGER, vessel_id INTEGER)")
            con.executemany("INSERT INTO vessel_command VALUES (?, ?)",
                            [(t, v) for v, first in first_commands.items() for t in range(first, db_ticks)])
        con.commit()
        con.close()
    procs = os.path.join(d, "procs.tsv")
    with open(procs, "w") as f:
        for label, code in {**NORMAL, **(exits or {})}.items():
            f.write(f"{label}\t{1000 + len(label)}\t{len(label)}\t{code}\t{'TERM' if label in stopped else '-'}\t0\t"
                    f"{(restarts or {}).get(label, 0)}\n")
    fault_file = os.path.join(d, "faults.tsv")
    with open(fault_file, "w") as f:
        for label, code, epoch in faults:
            f.write(f"{label}\t{code}\t{epoch}\t1\tnone\n")
    r = subprocess.run([sys.executable, verdict, "verdict", "--out", d, "--processes", procs, "--faults", fault_file,
                        "--ended-by", ended_by, "--record", "1", "--wall-timeout", "900", "--external", external],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{name}: run_verdict.py failed: {r.stderr}")
    out = json.load(open(os.path.join(d, "result.json")))
    assert r.stdout.split() == [str(out["exit_code"]), str(out["outcome"])], (name, r.stdout)
    assert out["valid"] == (out["exit_code"] == 0), name
    return out

def check(name, out, code, text=None):
    if out["exit_code"] != code or (text and not any(text in x for x in out["invalid_reasons"] + [out.get("failure", "")])):
        sys.exit(f"{name}: exit code {out['exit_code']} (expected {code}), reasons {out['invalid_reasons']}, "
                 f"failure {out.get('failure')!r}; expected a reason with {text!r}")
    print(f"ok: {name}: {code} {out['invalid_reasons'][:1]}")

done = {"outcome": "captured", "ticks": 100, "lost_vessels": []}
check("completed", case("completed", result=done), 0)
check("all collided", case("all collided", result=dict(done, outcome="all_collided")), 0)
check("failure", case("failure", result={"outcome": "failed", "failure": "boom", "ticks": 100}, exits={"world": 3}), 3, "boom")
out = case("world killed", exits={"world": 137}, db_ticks=57, finished=False)
check("world killed", out, 3, "usv_world died (signal 9 (SIGKILL)) at tick 57")
check("world bad input", case("world bad input", exits={"world": 2}, db_ticks=None), 2, "refused its input")
check("world crash after result", case("world crash after result", result=done, exits={"world": 134}), 4, "SIGABRT")
lost = dict(done, lost_vessels=[{"id": 2, "sim_time_s": 3.5, "reason": "silent"}])
check("false loss", case("false loss", result=lost), 5, "yet its agent ran to the end")
check("killed agent", case("killed agent", result=lost, exits={"agent_2": 137}), 4, "vessel 2 lost (silent) at 3.5 s")
check("external lost", case("external lost", result=lost, external="2"), 5, "external")
lost_twice = dict(done, lost_vessels=[{"id": 2, "sim_time_s": 3.5, "reason": "silent", "times_lost": 2, "status": "active"}])
out = case("lost twice", result=lost_twice)
check("lost twice", out, 5, "vessel 2 lost (silent) at 3.5 s, 2 times in all, yet its agent ran to the end")
assert sum("vessel 2" in x for x in out["invalid_reasons"]) == 1, out["invalid_reasons"]
check("recorder lost data", case("recorder lost data", result=done, exits={"recorder": 3}), 6, "lost data (exit code 3)")
check("short run.db", case("short run.db", result=done, db_ticks=80), 6, "run_status up to tick 80, the world ran 100")
check("no run.db", case("no run.db", result=done, db_ticks=None), 6, "no readable run.db")
check("unclosed run.db", case("unclosed run.db", result=done, closed=False), 6, "did not close run.db")
lockstep = dict(done, time_mode="lockstep")
check("every command logged", case("every command logged", result=lockstep, first_commands={1: 0, 2: 0}), 0)
check("first commands missed", case("first commands missed", result=lockstep, first_commands={1: 0, 2: 9}), 6,
      "misses vessel 2's commands before tick 9")
check("real time starts anywhere", case("real time starts anywhere", result=dict(done, time_mode="realtime"),
                                        first_commands={1: 0, 2: 9}), 0)
out = case("recorder gone", result={"outcome": "failed", "failure": "stopped by a signal", "ticks": 40}, exits={"recorder": 137},
           stopped=("world", "coordinator", "agent_1", "agent_2"), ended_by="recorder-gone", db_ticks=40, finished=False)
check("recorder gone", out, 6, "usv_recorder ended during the run (signal 9 (SIGKILL))")
out = case("coordinator restarted", result=done, restarts={"coordinator": 1},
           faults=[("coordinator", 137, 1000 + 30 * 0.01 + 0.001)])
check("coordinator restarted", out, 4, "restarted")
assert out["faults"][0]["tick"] == 30 and out["faults"][0]["exit"] == "signal 9 (SIGKILL)", out["faults"]
check("interrupted", case("interrupted", result={"outcome": "failed", "failure": "stopped by a signal"},
                          stopped=tuple(NORMAL), ended_by="interrupted"), 130, "interrupted")
check("vanished agents", case("vanished agents", exits={"world": 139, "agent_1": 3, "agent_2": 3, "coordinator": 3},
                              db_ticks=10, finished=False), 3, "usv_world died (signal 11")
out = json.load(open(os.path.join(scratch, "vanished agents", "result.json")))
assert not any("agent_1" in x for x in out["invalid_reasons"]), "an agent's exit 3 after the world's death counted"
procs = json.load(open(os.path.join(scratch, "completed", "processes.json")))
assert procs["world"] == {"pid": 1005, "namespace_pid": 5, "exit_code": 0, "stopped_by_run_sh": None}, procs["world"]
PY
pass "run_verdict: every exit code from made-up run folders"
