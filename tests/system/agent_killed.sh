#!/usr/bin/env bash
# kill -9 of one agent mid-run: the world notices (its participant is gone), marks the vessel lost, the hunt goes on
# with the others and the run still ends; run.sh did not kill that agent, so the run is not
# the undisturbed one: exit code 4, result.json valid false with the reason.
source "$(dirname "$0")/lib.sh"

run_dir=$scratch/killed
"$run_sh" "$source_dir/deploy/scenarios/default.yaml" --out "$run_dir" --progress-interval 0.1 --domain 31 >"$scratch/run.out" 2>&1 &
launcher=$!

# Wait for 10 s of sim time, then kill agent 2 without warning.
for _ in $(seq 1 1200); do
  if grep -qE '^t= *([1-9][0-9]|[1-9][0-9][0-9])\.[0-9] s' "$run_dir/world.log" 2>/dev/null; then break; fi
  kill -0 "$launcher" 2>/dev/null || fail "the run ended before the kill: $(tail -5 "$scratch/run.out")"
  sleep 0.1
done
victim=$(awk '$1 == "agent_2" { print $2 }' "$run_dir/pids.txt")
[[ -n "$victim" ]] || fail "no pid for agent_2 in pids.txt"
kill -9 "$victim"
status=0
wait "$launcher" || status=$?
[[ $status -eq 4 ]] || fail "run.sh exited $status after the kill, expected 4 (a process killed) (see $scratch/run.out)"

result=$run_dir/result.json
expect_json "$result" '[l["id"] for l in r["lost_vessels"]]' '[2]'
expect_json "$result" 'r["lost_vessels"][0]["reason"]' 'process gone'
expect_json "$result" '[v["status"] for v in r["vessels"] if v["id"] == 2]' "['lost']"
expect_json "$result" 'r["outcome"] in ("captured", "timeout", "escaped")' True
expect_json "$result" 'r["collisions"]' 0
expect_json "$run_dir/processes.json" 'r["agent_2"]["exit_code"]' 137
expect_json "$result" 'r["valid"]' False
expect_json "$result" 'r["exit_code"]' 4
expect_json "$result" '[(f["process"], f["exit_code"]) for f in r["faults"]]' "[('agent_2', 137)]"
expect_json "$result" 'any(x.startswith("vessel 2 lost") for x in r["invalid_reasons"])' True
all_exited_zero "$run_dir" agent_2
pass "agent 2 killed and marked lost at $(json "$result" 'r["lost_vessels"][0]["sim_time_s"]') s; outcome $(json "$result" 'r["outcome"]')"
