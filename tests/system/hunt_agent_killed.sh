#!/usr/bin/env bash
# kill -9 of one of four USVs mid-hunt: the world marks it lost (its process is gone), the coordinator re-assigns
# the slots to the three left, and the hunt still ends captured; run.sh exits 4 (a process
# killed that it did not kill: not the undisturbed run).
source "$(dirname "$0")/lib.sh"
scenario=$scratch/four.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" '
s["vessels"].append({"id": 4, "start": [250, 120], "heading_deg": 180})'
run_dir=$scratch/run
"$run_sh" "$scenario" --out "$run_dir" --progress-interval 0.1 >"$scratch/run.out" 2>&1 &
launcher=$!
for _ in $(seq 1 1200); do
  grep -qE '^t= *(1[2-9]|[2-9][0-9]|[1-9][0-9][0-9])\.[0-9] s' "$run_dir/world.log" 2>/dev/null && break
  kill -0 "$launcher" 2>/dev/null || fail "the run ended before the kill: $(tail -5 "$scratch/run.out")"
  sleep 0.1
done
victim=$(awk '$1 == "agent_3" { print $2 }' "$run_dir/pids.txt")
kill -9 "$victim"
status=0
wait "$launcher" || status=$?
[[ $status -eq 4 ]] || fail "run.sh exited $status, expected 4 (a process killed) (see $scratch/run.out)"
result=$run_dir/result.json
expect_json "$result" '[l["id"] for l in r["lost_vessels"]]' '[3]'
expect_json "$result" 'r["outcome"]' captured
expect_json "$result" 'r["collisions"]' 0
expect_json "$result" 'r["valid"]' False
expect_json "$result" 'any(x.startswith("vessel 3 lost") for x in r["invalid_reasons"])' True
all_exited_zero "$run_dir" agent_3
# The coordinator re-assigned: its last assignment names the three survivors only.
python3 - "$run_dir/assignments.csv" <<'PY' || fail "no re-assignment to the three survivors in assignments.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last_epoch = max(int(r["epoch"]) for r in rows)
ids = sorted({int(r["vessel_id"]) for r in rows if int(r["epoch"]) == last_epoch})
sys.exit(0 if ids == [1, 2, 4] else 1)
PY
pass "USV 3 of 4 killed at ~12 s; lost at $(json "$result" 'r["lost_vessels"][0]["sim_time_s"]') s; captured at $(json "$result" 'r["capture_time_s"]') s"
