#!/usr/bin/env bash
# run.sh's exit codes: a normal run exits 0 and result.json says valid; bad input exits 2
# before anything starts. (A killed agent, 4: agent_killed.sh; a killed world, 3:
# world_killed.sh; a killed recorder, 6: recorder_killed.sh; a used --out, 7: out_in_use.sh.)
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 10'
run_dir=$scratch/run
status=0
"$run_sh" "$scenario" --out "$run_dir" >"$scratch/run.out" 2>&1 || status=$?
[[ $status -eq 0 ]] || fail "a normal run exited $status: $(tail -3 "$scratch/run.out")"
result=$run_dir/result.json
expect_json "$result" 'r["outcome"]' timeout
expect_json "$result" 'r["valid"]' True
expect_json "$result" 'r["invalid_reasons"]' '[]'
expect_json "$result" 'r["exit_code"]' 0
expect_json "$result" 'r["faults"]' '[]'
all_exited_zero "$run_dir"
# Host PIDs: the test runs in its own pid namespace, so they differ from those run.sh saw.
expect_json "$run_dir/processes.json" 'r["world"]["namespace_pid"]' "$(awk '$1 == "world" { print $2 }' "$run_dir/pids.txt")"
expect_json "$run_dir/processes.json" 'all(p["pid"] != p["namespace_pid"] for p in r.values())' True

refused() {  # refused TEXT ARGS...: run.sh ARGS exits 2 and says TEXT
  local text=$1 out status=0; shift
  out=$("$run_sh" "$@" 2>&1) || status=$?
  [[ $status -eq 2 ]] || fail "run.sh $* exited $status, expected 2 (bad input): $out"
  grep -qF -- "$text" <<<"$out" || fail "run.sh $*: the message lacks '$text': $out"
}
bad=$scratch/bad.yaml
scenario_variant "$scenario" "$bad" 's["simulation"]["step_s"] = -1'
refused "'simulation.step_s'" "$bad" --out "$scratch/bad-run"
[[ ! -e "$scratch/bad-run" ]] || fail "run.sh created a run folder for a bad scenario"
refused "unknown flag --frobnicate" "$scenario" --frobnicate
refused "--view-linger goes with --view" "$scenario" --view-linger 1
refused "not found" "$scratch/missing.yaml"
refused "--expect-readers must be 0..1000, got 'two'" "$scenario" --expect-readers two
help=$("$run_sh" --help)
for code in 0 2 3 4 5 6 7 130; do
  grep -qE "^  $code +[a-z]" <<<"$help" || fail "run.sh --help does not document exit code $code"
done
pass "exit codes: a normal run 0 (valid, host PIDs), bad input 2"
