#!/usr/bin/env bash
# Two run.sh on one --out: the second fails at once (exit 7, "in use") and leaves the first
# run alone; a folder holding a finished run is refused (7) unless --force.
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 10'
run_dir=$scratch/run
"$run_sh" "$scenario" --out "$run_dir" --progress-interval 0.1 >"$scratch/first.out" 2>&1 &
first=$!
wait_for_sim_time "$run_dir" 0.1 "$first"
status=0
"$run_sh" "$scenario" --out "$run_dir" >"$scratch/second.out" 2>&1 || status=$?
[[ $status -eq 7 ]] || fail "the second run.sh on one --out exited $status, expected 7: $(cat "$scratch/second.out")"
grep -q "is in use: another run.sh" "$scratch/second.out" || fail "no clear message: $(cat "$scratch/second.out")"
kill -0 "$first" 2>/dev/null || fail "the first run ended while the second was refused (it should still be running)"
status=0
wait "$first" || status=$?
[[ $status -eq 0 ]] || fail "the first run exited $status: $(tail -3 "$scratch/first.out")"
expect_json "$run_dir/result.json" 'r["valid"]' True
[[ $(grep -c "^world " "$run_dir/pids.txt") -eq 1 ]] || fail "pids.txt holds more than one world: the runs mixed"

status=0
"$run_sh" "$scenario" --out "$run_dir" >"$scratch/third.out" 2>&1 || status=$?
[[ $status -eq 7 ]] || fail "run.sh into a folder holding a run exited $status, expected 7"
grep -q "holds another run" "$scratch/third.out" || fail "no clear message: $(cat "$scratch/third.out")"
status=0
"$run_sh" "$scenario" --out "$run_dir" --force >"$scratch/forced.out" 2>&1 || status=$?
[[ $status -eq 0 ]] || fail "run.sh --force exited $status: $(tail -3 "$scratch/forced.out")"
expect_json "$run_dir/result.json" 'r["valid"]' True
pass "--out locked: a second run.sh refused at once (7); an old run refused (7), replaced with --force"
