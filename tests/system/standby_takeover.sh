#!/usr/bin/env bash
# Issue 11 test (f): kill -9 of the primary coordinator mid-hunt with a hot standby running
# (run.sh --standby-coordinator). The standby has computed every tick in the shadow, takes
# over once the primary's lease has run out, and is not restarted; the hunt is captured, the
# run stays valid, and it is the undisturbed run: trajectory.csv equals that of the same
# scenario and seed played without any standby. result.json names the take-over and the
# longest gap in assignments, which in lock-step is at most one tick (no tick without an
# assignment), whatever the wall time the lease took.
source "$(dirname "$0")/lib.sh"

scenario=$source_dir/deploy/scenarios/paper_hunt_escape.yaml
plain=$scratch/plain
"$run_sh" "$scenario" --out "$plain" --domain 41 >"$scratch/plain.out" 2>&1 || fail "run without standby: run.sh exited $? ($(tail -3 "$scratch/plain.out"))"
expect_json "$plain/result.json" 'r["outcome"]' captured

run_dir=$scratch/takeover
"$run_sh" "$scenario" --out "$run_dir" --domain 42 --standby-coordinator --progress-interval 0.1 >"$scratch/run.out" 2>&1 &
launcher=$!
wait_for_sim_time "$run_dir" 10 "$launcher"
primary=$(pid_in_run "$run_dir" coordinator)
kill -9 "$primary"
status=0
wait "$launcher" || status=$?
[[ $status -eq 0 ]] || fail "run.sh exited $status after the primary coordinator was killed, expected 0: $(tail -5 "$scratch/run.out")"

result=$run_dir/result.json
[[ "$(pid_in_run "$run_dir" coordinator)" == "$primary" ]] || fail "run.sh restarted the coordinator although the standby took over"
expect_json "$result" 'r["outcome"]' captured
expect_json "$result" 'r["valid"]' True
expect_json "$result" '[(f["process"], f["exit_code"], f["action"]) for f in r["faults"]]' "[('coordinator', 137, 'taken over by the standby')]"
expect_json "$result" 'r["coordinator_takeover"]["took_over"]' True
expect_json "$result" 'r["coordinator_takeover"]["seamless"]' True
expect_json "$result" 'r["coordinator_takeover"]["in_step"]' True
expect_json "$result" 'r["coordinator_takeover"]["mismatches"]' 0
# The shadow was compared with the primary up to the kill (10 s of sim time at 0.05 s a tick).
expect_json "$result" 'r["coordinator_takeover"]["compared_ticks"] >= 200' True
expect_json "$result" 'r["coordinator_takeover"]["tick"] >= 200' True
expect_json "$result" 'r["coordinator_takeover"]["longest_assignment_gap_ticks"] <= 1' True
expect_json "$run_dir/processes.json" 'sorted(r)' "$(python3 -c 'import json,sys; print(sorted(set(json.load(open(sys.argv[1]))) | {"standby_coordinator"}))' "$plain/processes.json")"
expect_json "$run_dir/processes.json" 'r["standby_coordinator"]["exit_code"]' 0
expect_json "$run_dir/processes.json" '"restarts" in r["coordinator"]' False
grep -q "standby taking over at tick" "$run_dir/standby_coordinator.log" || fail "standby_coordinator.log does not mark the take-over"

# Seamless: the same hunt as without any standby, to the last digit.
cmp -s "$plain/trajectory.csv" "$run_dir/trajectory.csv" || fail "trajectory.csv differs from the run without standby"
for key in outcome capture_time_s ticks phase_changes; do
  [[ "$(json "$plain/result.json" "r['$key']")" == "$(json "$result" "r['$key']")" ]] ||
    fail "result.json $key differs from the run without standby: $(json "$result" "r['$key']"), without: $(json "$plain/result.json" "r['$key']")"
done

# The narrow window, forced: the primary dies right after the fleet assignment of the tick
# its hunt enters a new phase, before that tick's status. The agents have the tick; the
# standby repeats the status, so result.json dates the phase change as without standby.
change_tick=$(python3 - "$plain/result.json" "$scenario" <<'PY'
import json, sys, yaml
step = yaml.safe_load(open(sys.argv[2]))["simulation"]["step_s"]
changes = [p for p in json.load(open(sys.argv[1]))["phase_changes"] if p["sim_time_s"] > 0]
print(round(changes[0]["sim_time_s"] / step))
PY
)
window_dir=$scratch/window
USV_FAULT_KILL_AFTER_FLEET_ASSIGNMENT=$change_tick "$run_sh" "$scenario" --out "$window_dir" --domain 43 --standby-coordinator >"$scratch/window.out" 2>&1 ||
  fail "run.sh exited $? with the primary killed after tick $change_tick's fleet assignment: $(tail -5 "$scratch/window.out")"
expect_json "$window_dir/result.json" '[(f["process"], f["exit_code"]) for f in r["faults"]]' "[('coordinator', 137)]"
expect_json "$window_dir/result.json" 'r["coordinator_takeover"]["seamless"]' True
# The world went on to the next tick, which the standby publishes first.
expect_json "$window_dir/result.json" 'r["coordinator_takeover"]["tick"]' "$((change_tick + 1))"
cmp -s "$plain/trajectory.csv" "$window_dir/trajectory.csv" || fail "trajectory.csv differs from the run without standby (primary killed after tick $change_tick's fleet assignment)"
for key in outcome capture_time_s ticks phase_changes; do
  [[ "$(json "$plain/result.json" "r['$key']")" == "$(json "$window_dir/result.json" "r['$key']")" ]] ||
    fail "result.json $key differs from the run without standby (primary killed after tick $change_tick's fleet assignment): $(json "$window_dir/result.json" "r['$key']")"
done

gap_ticks=$(json "$result" 'r["coordinator_takeover"]["longest_assignment_gap_ticks"]')
gap_wall=$(json "$result" 'r["coordinator_takeover"]["longest_assignment_gap_wall_s"]')
echo "take-over at tick $(json "$result" 'r["coordinator_takeover"]["tick"]') (sim $(json "$result" 'r["coordinator_takeover"]["sim_time_s"]') s);" \
  "primary seen gone after $(json "$result" 'r["coordinator_takeover"]["primary_gone_seen_after_s"]') s;" \
  "longest gap in assignments: $gap_ticks tick(s), $gap_wall s wall"
pass "primary coordinator killed at ~10 s, and after tick $change_tick's fleet assignment (a phase change): the standby took over seamlessly; captured at $(json "$result" 'r["capture_time_s"]') s as without standby; longest assignment gap $gap_ticks tick(s) / $gap_wall s"
