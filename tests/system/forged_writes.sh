#!/usr/bin/env bash
# Issue 11 test (e): a stranger on the plain-profile domain (usv_forge) writes every forgery
# of the issue once: an obstacle map without islands (before the run starts, kept for late
# joiners while it lives), then, once every process of the run has matched it and the world
# is at tick 40: RunStatus and FleetState with finished = true, TargetState, VesselState,
# RunStatus and FleetState stamped with tick 2^64-2, commands for 8 vessel ids outside the
# scenario, Assignments sending vessel 1 to a far corner, and HuntStatus in phase DONE (now
# and at tick 2^64-2); it stays until the run ends.
# (A second command writer for a real vessel is system.stray_command.) The run must be
# byte-identical to an undisturbed one, every process must exit 0, and the refusals must be
# counted: result.json, the recorder's log and run.db meta, the agents' and the
# coordinator's logs.
source "$(dirname "$0")/lib.sh"

scenario=$scratch/short.yaml
# Long enough (in wall time) for the forger to match every process of the run first.
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 50; s["simulation"]["step_s"] = 0.02'
forge_tick=40

"$run_sh" "$scenario" --out "$scratch/reference" --domain 73 --timeout 300 >"$scratch/reference.out" 2>&1 ||
  fail "reference run failed: $(tail -5 "$scratch/reference.out")"

# The forger first: its empty map is on the domain before any agent looks for one.
timeout -k 5 300 "$bin_dir/usv_forge" --scenario "$scenario" --domain 74 --at "$forge_tick" \
  >"$scratch/forge.jsonl" 2>"$scratch/forge.err" &
forger=$!
kill_at_exit "$forger"
run_dir=$scratch/run
launcher_status=0
"$run_sh" "$scenario" --out "$run_dir" --domain 74 --timeout 300 >"$scratch/run.out" 2>&1 || launcher_status=$?
forge_status=0
wait "$forger" || forge_status=$?
((forge_status == 0)) || fail "usv_forge exited $forge_status: $(tail -3 "$scratch/forge.err")"
((launcher_status == 0)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"
expect_json <(grep '"summary"' "$scratch/forge.jsonl") 'r["failed"] == 0 and r["forgeries"] >= 20 and r["readers_matched"]' True
all_exited_zero "$run_dir"

result=$run_dir/result.json
expect_json "$result" 'len(r["lost_vessels"])' 0
expect_json "$result" 'r["foreign_commands"]' "[]"
# The forged hunt statuses date no phase change; the world names what it refused.
[[ "$(json "$scratch/reference/result.json" 'r["phase_changes"]')" == "$(json "$result" 'r["phase_changes"]')" ]] ||
  fail "result.json phase_changes differ from the undisturbed run: $(json "$result" 'r["phase_changes"]')"
expect_json "$result" 'sorted({s["reason"] for s in r["refused_hunt_statuses"]})' "['never the coordinator in charge', \"tick beyond the world's\"]"
expect_json "$scratch/reference/result.json" 'r["refused_hunt_statuses"]' "[]"
# The bogus ids were dropped before they were stored, and counted.
expect_json "$result" 'r["unknown_vessel_commands"] >= 8' True
cmp -s "$scratch/reference/trajectory.csv" "$run_dir/trajectory.csv" ||
  fail "the trajectory differs from the undisturbed run (a forgery was taken)"
cmp -s "$scratch/reference/assignments.csv" "$run_dir/assignments.csv" ||
  fail "the coordinator's assignments differ from the undisturbed run"

# Refusals, counted where each reader is.
python3 - "$run_dir/run.db" <<'EOF' || fail "run.db meta does not count the refused samples"
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
meta = dict(db.execute("SELECT key, value FROM meta"))
refused = int(meta["refused_samples"])
detail = meta["refused_by_topic"]
# Each forged topic is refused at least once. How many of the same-instance forgeries of
# one topic reach the recorder before the run ends depends on timing, so no total here.
assert refused >= 6, (refused, detail)
# The recorder reads the fleet state and the fleet assignment in place of the per-vessel
# states, the target state, the run status and the keyed assignments (docs/recording.md).
for topic in ("usv/fleet_state", "usv/obstacle_map", "usv/vessel_command", "usv/fleet_assignment", "usv/hunt_status"):
    assert topic in detail, (topic, detail)
assert meta["reader_losses"] == "none", meta["reader_losses"]
# Nothing forged was recorded: no row beyond the world's last tick, no finished status but one.
last = db.execute("SELECT MAX(tick) FROM run_status").fetchone()[0]
assert db.execute("SELECT COUNT(*) FROM run_status WHERE finished = 1").fetchone()[0] == 1
for table in ("vessel_state", "target_state", "assignment"):
    beyond = db.execute(f"SELECT COUNT(*) FROM {table} WHERE tick > ? OR tick < 0", (last + 1,)).fetchone()[0]
    assert beyond == 0, (table, beyond)
print(f"run.db: refused_samples={refused} ({detail})")
EOF
grep -q "recorder: refused [1-9]" "$run_dir/recorder.log" || fail "the recorder's log does not report its refusals"
grep -q "coordinator: trust: refused_samples=[1-9]" "$run_dir/coordinator.log" ||
  fail "the coordinator's log does not report the refused fleet states"
for log in "$run_dir"/agent_*.log; do
  grep -q "trust: refused_samples=[1-9]" "$log" || fail "$(basename "$log") does not report refused samples"
done
grep -q "obstacle_map [1-9]" "$run_dir"/agent_*.log || fail "no agent reports the refused obstacle map"
grep -q "assignment [1-9]" "$run_dir/agent_1.log" || fail "agent 1 does not report the refused assignments"
pass "every forgery at tick $forge_tick was refused; trajectory identical over $(json "$result" 'r["ticks"]') ticks, unknown-id commands $(json "$result" 'r["unknown_vessel_commands"]'), all processes exited 0"
