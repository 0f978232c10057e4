#!/usr/bin/env bash
# Issue 12 (b): the bridge of the real boat (vessel 2, the boat in a box behind gpsd) is
# killed with SIGKILL mid-run, so it cannot send a stop order. The boat box must stop by its
# own lost-link rule; the world must mark vessel 2 stale, then lost (reports stopped); the
# coordinator must re-assign the slots without it, and the hunt must go on to its end.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/gpsd_scenario.sh"
domain=62
run_dir=$scratch/run
make_gpsd_scenario "$scratch/real.yaml" 40

"$run_sh" "$scratch/real.yaml" --out "$run_dir" --domain "$domain" --external 2 --timeout 300 \
  --progress-interval 0.1 >"$scratch/run.out" 2>&1 &
launcher=$!
kill_at_exit "$launcher"
start_boat_box "$scratch/real.yaml" 2 "$gpsd_origin" "$orders_port" boat --fix-rate-hz 10 --lost-link-s 2
start_gpsd "$scratch/boat.gps" "$gpsd_port" gpsd
start_gpsd_bridge "$scratch/real.yaml" 2 "$gpsd_port" "$orders_port" "$domain" bridge

# Once the boat is under way on the bridge's orders, kill the bridge.
wait_for_sim_time "$run_dir" 15 "$launcher"
wait_for_line "$scratch/boat.log" " underway orders=[1-9]" "$boat_pid" "usv_boat_box"
kill -KILL "$bridge_pid"
wait "$bridge_pid" 2>/dev/null || true
killed_at=$(awk '$1 == "t=" { t = $2 } END { print t }' "$run_dir/world.log")
echo "killed usv_gpsd_bridge at about t=$killed_at s"
wait_for_line "$scratch/boat.log" "stopping \(lost-link rule\)" "$boat_pid" "usv_boat_box"

launcher_status=0
wait "$launcher" || launcher_status=$?
stop_and_wait "$boat_pid" || fail "usv_boat_box did not exit cleanly: $(tail -3 "$scratch/boat.log")"
stop_and_wait "$gpsd_pid" || true
# 5: an external vessel was lost (docs/deploy.md, run.sh exit codes); the run itself is sound.
((launcher_status == 0 || launcher_status == 5)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"

result=$run_dir/result.json
expect_json "$result" 'r["outcome"] in ("captured", "timeout")' True
expect_json "$result" '[v["reason"] for v in r["lost_vessels"] if v["id"] == 2]' "['reports stopped']"
expect_json "$result" '[v["status"] for v in r["vessels"] if v["id"] == 2]' "['lost']"
expect_json "$result" 'r["external_vessels"]["vessels"][0]["times_stale"] >= 1' True
grep -qi "stale" "$run_dir/world.log" || fail "world.log does not say vessel 2 went stale"
# The hunt went on after the loss: the world's clock passed it by more than lost_after_s.
expect_json "$result" "r['sim_time_s'] > $killed_at + 10" True

# The coordinator re-assigned: its last assignment names the two simulated vessels only.
python3 - "$run_dir/assignments.csv" <<'PY' || fail "no re-assignment without vessel 2 in assignments.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last_epoch = max(int(r["epoch"]) for r in rows)
ids = sorted({int(r["vessel_id"]) for r in rows if int(r["epoch"]) == last_epoch})
print(f"last assignment epoch {last_epoch}: vessels {ids}")
sys.exit(0 if ids == [1, 3] else 1)
PY

boat=$scratch/boat.json
expect_json "$boat" 'r["lost_link_stops"] >= 1' True
expect_json "$boat" 'r["stopped_at_exit"]' True
expect_json "$boat" 'r["final_speed_mps"] < 0.5' True
pass "bridge killed at t=$killed_at s: the boat box stopped on its lost-link rule, vessel 2 stale then lost, slots re-assigned, outcome $(json "$result" 'r["outcome"]')"
