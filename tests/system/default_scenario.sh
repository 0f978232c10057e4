#!/usr/bin/env bash
# The default scenario, launched the way a user launches it, plays to its end: captured,
# no collision, every process exited 0, the run folder complete.
source "$(dirname "$0")/lib.sh"

run_dir=$scratch/default
"$run_sh" "$source_dir/deploy/scenarios/default.yaml" --out "$run_dir" --domain 11 || fail "run.sh exited $?"

result=$run_dir/result.json
expect_json "$result" 'r["outcome"]' captured
expect_json "$result" 'r["collisions"]' 0
expect_json "$result" 'r["rejected_commands"]' 0
expect_json "$result" 'len(r["vessels"])' 3
expect_json "$result" 'len(r["lost_vessels"])' 0
expect_json "$result" 'all(v["path_length_m"] > 50 for v in r["vessels"])' True
expect_json "$result" 'all(v["min_obstacle_distance_m"] is None or v["min_obstacle_distance_m"] > 0 for v in r["vessels"])' True
expect_json "$result" 'r["capture_time_s"] is not None and 0 < r["capture_time_s"] <= r["sim_time_s"]' True
expect_json "$result" 'set(["outcome","capture_time_s","sim_time_s","wall_time_s","collisions","strategy_collisions","collisions_by_kind","seed","vessels"]) <= set(r.keys())' True
expect_json "$result" 'sorted(r["collisions_by_kind"])' "['target-obstacle', 'vessel-obstacle', 'vessel-target', 'vessel-vessel']"
expect_json "$result" 'r["strategy_collisions"]' 0
expect_separation_floor "$result" "$source_dir/deploy/scenarios/default.yaml"
all_exited_zero "$run_dir"
for f in world.log coordinator.log agent_1.log agent_2.log agent_3.log trajectory.csv processes.json; do
  [[ -s "$run_dir/$f" ]] || fail "run folder lacks $f"
done
# The first tick waited for every reader run.sh started (run.sh --expect-readers), and they came.
grep -q "starting without the others" "$run_dir/world.log" "$run_dir/coordinator.log" &&
  fail "a process started without the readers it expected: $(grep -h "starting without" "$run_dir"/*.log)"
# The recorder has every tick from tick 0 on.
expect_json "$run_dir/result.json" 'r["ticks"] + 1' "$(python3 -c 'import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute("SELECT COUNT(DISTINCT tick) FROM run_status WHERE tick >= 0").fetchone()[0])' "$run_dir/run.db")"
# The trajectory holds the target (id 0) and every vessel at every tick.
ticks=$(json "$result" 'r["ticks"]')
rows=$(($(wc -l <"$run_dir/trajectory.csv") - 1))
[[ $rows -eq $(((ticks + 1) * 4)) ]] || fail "trajectory.csv has $rows rows, expected $(((ticks + 1) * 4))"
pass "default scenario captured at $(json "$result" 'r["capture_time_s"]') s sim time, $(json "$result" 'r["wall_time_s"]') s wall"
