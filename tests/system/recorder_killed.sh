#!/usr/bin/env bash
# kill -9 of the recorder mid-run: its log is incomplete, so run.sh ends the run at once with
# the lost-data exit code (6); result.json says why.
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 60'
run_dir=$scratch/run
"$run_sh" "$scenario" --out "$run_dir" --progress-interval 0.1 >"$scratch/run.out" 2>&1 &
launcher=$!
wait_for_sim_time "$run_dir" 5 "$launcher"
kill -9 "$(pid_in_run "$run_dir" recorder)"
killed_at=$SECONDS
status=0
wait "$launcher" || status=$?
took=$((SECONDS - killed_at))
[[ $status -eq 6 ]] || fail "run.sh exited $status after the recorder was killed, expected 6 (data lost): $(tail -3 "$scratch/run.out")"
((took <= 60)) || fail "run.sh took $took s to end after the recorder died"
result=$run_dir/result.json
expect_json "$result" 'r["outcome"]' failed
expect_json "$result" 'r["exit_code"]' 6
expect_json "$result" '"usv_recorder ended during the run (signal 9" in r["failure"]' True
expect_json "$result" '[(f["process"], f["exit_code"]) for f in r["faults"]]' "[('recorder', 137)]"
pass "recorder killed at ~5 s: run ended $took s later with exit code 6"
