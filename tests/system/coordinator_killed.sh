#!/usr/bin/env bash
# kill -9 of the coordinator mid-run: run.sh restarts it with the same arguments, the hunt
# still ends with a completed outcome, and the restart is in result.json's faults and makes
# the run invalid (exit code 4: not the undisturbed run).
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 20'
run_dir=$scratch/run
"$run_sh" "$scenario" --out "$run_dir" --progress-interval 0.1 --timeout 300 >"$scratch/run.out" 2>&1 &
launcher=$!
wait_for_sim_time "$run_dir" 5 "$launcher"
first=$(pid_in_run "$run_dir" coordinator)
kill -9 "$first"
status=0
wait "$launcher" || status=$?
[[ $status -eq 4 ]] || fail "run.sh exited $status after the coordinator was killed, expected 4: $(tail -3 "$scratch/run.out")"
[[ "$(pid_in_run "$run_dir" coordinator)" != "$first" ]] || fail "the coordinator was not started again (pids.txt)"
grep -q "restart 1 after 137" "$run_dir/coordinator.log" || fail "coordinator.log does not mark the restart"
# The replacement must not take the killed one's shared-memory port (docs/topics.md).
grep -q "restart 1 after 137 (DDS profile .*/localhost_udp.xml)" "$run_dir/coordinator.log" ||
  fail "the coordinator was not restarted on UDP only: $(grep restart "$run_dir/coordinator.log")"
result=$run_dir/result.json
expect_json "$result" 'r["outcome"] in ("captured", "escaped", "timeout")' True
expect_json "$result" 'r["valid"]' False
expect_json "$result" '[(f["process"], f["exit_code"], f["action"]) for f in r["faults"]]' "[('coordinator', 137, 'restarted (1 of 3)')]"
expect_json "$result" 'any("restarted" in x for x in r["invalid_reasons"])' True
expect_json "$run_dir/processes.json" 'r["coordinator"]["restarts"]' 1
pass "coordinator killed at ~5 s, restarted; outcome $(json "$result" 'r["outcome"]'), exit code 4"
