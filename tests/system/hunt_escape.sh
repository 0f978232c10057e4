#!/usr/bin/env bash
# Fig. 24-25: the paper's hunt of a target that flees to the boundary and turns away from
# the USVs it detects ends captured, without collision.
source "$(dirname "$0")/lib.sh"
run_dir=$scratch/escape
"$run_sh" "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" --out "$run_dir" >/dev/null || fail "run.sh exited $?"
result=$run_dir/result.json
expect_json "$result" 'r["outcome"]' captured
expect_json "$result" 'r["collisions"]' 0
expect_json "$result" '"encircle" in [p["phase"] for p in r["phase_changes"]]' True
expect_separation_floor "$result" "$source_dir/deploy/scenarios/paper_hunt_escape.yaml"
all_exited_zero "$run_dir"
pass "escaping target captured at $(json "$result" 'r["capture_time_s"]') s"
