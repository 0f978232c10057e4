#!/usr/bin/env bash
# kill -9 of the world mid-run: run.sh stops every other process at once (one grace period
# for all), ends within a bound with the "failed" exit code (3), and result.json says failed
# with the reason and the last tick of run.db.
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 60'
run_dir=$scratch/run
"$run_sh" "$scenario" --out "$run_dir" --progress-interval 0.1 >"$scratch/run.out" 2>&1 &
launcher=$!
wait_for_sim_time "$run_dir" 5 "$launcher"
kill -9 "$(pid_in_run "$run_dir" world)"
killed_at=$SECONDS
status=0
wait "$launcher" || status=$?
took=$((SECONDS - killed_at))
[[ $status -eq 3 ]] || fail "run.sh exited $status after the world was killed, expected 3 (failed): $(tail -3 "$scratch/run.out")"
# SIGTERM to all, 5 s grace for all together, SIGKILL: far below 60 s even on a loaded machine.
((took <= 60)) || fail "run.sh took $took s to end after the world died"
result=$run_dir/result.json
expect_json "$result" 'r["outcome"]' failed
expect_json "$result" 'r["valid"]' False
expect_json "$result" 'r["exit_code"]' 3
expect_json "$result" '"usv_world died (signal 9 (SIGKILL)) at tick" in r["failure"]' True
expect_json "$result" '[f["process"] for f in r["faults"]]' "['world']"
expect_json "$run_dir/processes.json" 'r["world"]["exit_code"]' 137
expect_json "$run_dir/processes.json" 'r["world"]["stopped_by_run_sh"]' None
grep "did not stop" "$scratch/run.out" || true
pass "world killed at ~5 s: run.sh ended $took s later, exit 3; $(json "$result" 'r["failure"]')"
