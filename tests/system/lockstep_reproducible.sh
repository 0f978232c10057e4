#!/usr/bin/env bash
# Two lock-step runs of the same scenario and seed give the same run: result.json equal
# apart from the wall-clock figures (wall_time_s, timing), and the trajectories equal to the last digit.
source "$(dirname "$0")/lib.sh"

scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 40'
for i in 1 2; do
  "$run_sh" "$scenario" --out "$scratch/run$i" --domain $((20 + i)) >/dev/null || fail "run $i: run.sh exited $?"
  all_exited_zero "$scratch/run$i"
done
strip_wall() { python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); r.pop("wall_time_s"); r.pop("timing"); print(json.dumps(r, indent=1, sort_keys=True))' "$1"; }
diff <(strip_wall "$scratch/run1/result.json") <(strip_wall "$scratch/run2/result.json") || fail "result.json differs between the runs"
cmp -s "$scratch/run1/trajectory.csv" "$scratch/run2/trajectory.csv" || fail "trajectory.csv differs between the runs"
expect_json "$scratch/run1/result.json" 'r["ticks"]' 800
pass "two lock-step runs identical over $(json "$scratch/run1/result.json" 'r["ticks"]') ticks"
