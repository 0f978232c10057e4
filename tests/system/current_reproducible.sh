#!/usr/bin/env bash
# Issue 13: the ocean current and the open-water evader keep lock-step runs repeatable:
# two runs of each shipped scenario give equal result.json (wall-clock figures aside) and
# equal trajectories; and the current really moves the hulls (the two scenes differ).
source "$(dirname "$0")/lib.sh"

domain=40
for name in paper_hunt_current paper_hunt_open_water; do
  scenario=$scratch/$name.yaml
  scenario_variant "$source_dir/deploy/scenarios/$name.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 20'
  for i in 1 2; do
    domain=$((domain + 1))
    "$run_sh" "$scenario" --out "$scratch/$name-$i" --domain "$domain" >/dev/null || fail "$name run $i: run.sh exited $?"
    all_exited_zero "$scratch/$name-$i"
  done
  strip_wall() { python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); r.pop("wall_time_s"); r.pop("timing"); print(json.dumps(r, indent=1, sort_keys=True))' "$1"; }
  diff <(strip_wall "$scratch/$name-1/result.json") <(strip_wall "$scratch/$name-2/result.json") || fail "$name: result.json differs between the runs"
  cmp -s "$scratch/$name-1/trajectory.csv" "$scratch/$name-2/trajectory.csv" || fail "$name: trajectory.csv differs between the runs"
done
# Same starts, same escaping target as paper_hunt_escape: only the current differs, and it shows.
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scratch/still.yaml" 's["simulation"]["time_limit_s"] = 20'
"$run_sh" "$scratch/still.yaml" --out "$scratch/still" --domain $((domain + 1)) >/dev/null || fail "still water run: run.sh exited $?"
cmp -s "$scratch/paper_hunt_current-1/trajectory.csv" "$scratch/still/trajectory.csv" &&
  fail "the 1 m/s current left every trajectory as in still water"
pass "current and open-water lock-step runs identical twice over $(json "$scratch/paper_hunt_current-1/result.json" 'r["ticks"]') ticks"
