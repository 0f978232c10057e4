#!/usr/bin/env bash
# Fig. 21-22: the paper's hunt of a target that keeps its course ends captured, through
# the U-shaped ambush, the encircling circle and the capture circle.
source "$(dirname "$0")/lib.sh"
run_dir=$scratch/straight
"$run_sh" "$source_dir/deploy/scenarios/paper_hunt_straight.yaml" --out "$run_dir" >/dev/null || fail "run.sh exited $?"
result=$run_dir/result.json
expect_json "$result" 'r["outcome"]' captured
expect_json "$result" 'r["collisions"]' 0
expect_separation_floor "$result" "$source_dir/deploy/scenarios/paper_hunt_straight.yaml"
expect_json "$result" '[p["phase"] for p in r["phase_changes"]][:3]' "['pre_form', 'encircle', 'capture']"
all_exited_zero "$run_dir"
[[ $(wc -l <"$run_dir/distances.csv") -gt 10 ]] || fail "distances.csv is empty"
head -1 "$run_dir/distances.csv" | grep -q "manhattan_m,euclidean_m" || fail "distances.csv lacks the Eq. 25 and Euclidean columns"
pass "straight target captured at $(json "$result" 'r["capture_time_s"]') s"
