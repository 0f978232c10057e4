#!/usr/bin/env bash
# Issue 12 (a): a real-time hunt with vessel 2 a real boat. usv_boat_box plays the boat
# (3-DOF model in wall time) and writes GGA/RMC/HDT into a pty; a real gpsd reads it;
# usv_gpsd_bridge reads gpsd through libgps, publishes usv/vessel_report, steers vessel 2
# with the agents' planner and follower and sends NMEA orders (HSC + PUSVT) back to the
# boat box over UDP. Vessels 1 and 3 are simulated. The hunt must be captured, the run log
# must hold vessel 2's reports, and at the end the bridge must stop the boat (hunt-over).
# Prints and saves the fix-to-order latency through the bridge ($BUILD_DIR/gpsd_bridge_latency.json).
source "$(dirname "$0")/lib.sh"

source "$(dirname "$0")/gpsd_scenario.sh"
domain=61
run_dir=$scratch/run
make_gpsd_scenario "$scratch/real.yaml" 150

"$run_sh" "$scratch/real.yaml" --out "$run_dir" --domain "$domain" --external 2 --timeout 400 >"$scratch/run.out" 2>&1 &
launcher=$!
kill_at_exit "$launcher"
start_boat_box "$scratch/real.yaml" 2 "$gpsd_origin" "$orders_port" boat --fix-rate-hz 10
start_gpsd "$scratch/boat.gps" "$gpsd_port" gpsd
start_gpsd_bridge "$scratch/real.yaml" 2 "$gpsd_port" "$orders_port" "$domain" bridge

launcher_status=0
wait "$launcher" || launcher_status=$?
bridge_status=0
wait "$bridge_pid" || bridge_status=$?
boat_status=0
stop_and_wait "$boat_pid" || boat_status=$?
stop_and_wait "$gpsd_pid" || true
((launcher_status == 0)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"
((bridge_status == 0)) || fail "usv_gpsd_bridge exited $bridge_status: $(tail -5 "$scratch/bridge.log")"
((boat_status == 0)) || fail "usv_boat_box exited $boat_status: $(tail -5 "$scratch/boat.log")"

result=$run_dir/result.json
all_exited_zero "$run_dir"
expect_json "$result" 'r["outcome"]' captured
expect_json "$result" 'r["strategy_collisions"]' 0
expect_json "$result" 'len(r["lost_vessels"])' 0
expect_json "$result" '[v["status"] for v in r["vessels"] if v["id"] == 2]' "['active']"
expect_json "$result" '[v["path_length_m"] > 100 for v in r["vessels"] if v["id"] == 2]' '[True]'

# The run log holds vessel 2's reports, and vessel 2's states follow them.
reports=$(python3 - "$run_dir/run.db" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
print(db.execute("select count(*) from vessel_report where vessel_id = 2").fetchone()[0])
PY
) || fail "run.db has no vessel_report table"
((reports > 100)) || fail "run.db holds $reports reports of vessel 2, expected more than 100"
# The world accepted them all: the bridge never sends a report it must refuse.
expect_json "$result" 'r["external_vessels"]["rejected_reports"]["total"]' 0
expect_json "$result" 'r["external_vessels"]["vessels"][0]["accepted_reports"] > 100' True

# The chain's own counters: every order parsed by the boat box, none refused; the bridge
# stopped the boat when the hunt ended.
boat=$scratch/boat.json
expect_json "$boat" 'sum(r["orders_rejected"].values())' 0
expect_json "$boat" 'r["orders_accepted"] > 100' True
expect_json "$boat" 'r["last_stop_reason"]' hunt-over
expect_json "$boat" 'r["stopped_at_exit"]' True
grep -q "stop order sent to the autopilot (hunt-over)" "$scratch/bridge.log" || fail "the bridge did not say it stopped the boat"
bridge=$scratch/bridge.json
expect_json "$bridge" 'r["orders"] > 100' True

cp "$bridge" "${BUILD_DIR:-$source_dir/build}/gpsd_bridge_latency.json"
latency=$(json "$bridge" '"median %.1f ms, p95 %.1f ms, max %.1f ms over %d orders" % (r["median_ms"], r["p95_ms"], r["max_ms"], r["orders"])')
echo "fix-to-order latency through usv_gpsd_bridge: $latency (saved in ${BUILD_DIR:-build}/gpsd_bridge_latency.json)"
echo "boat box: fix written -> order back: $(json "$boat" '"median %.1f ms, p95 %.1f ms" % (r["fix_to_order_latency"]["median_ms"], r["fix_to_order_latency"]["p95_ms"])')"
pass "captured at $(json "$result" 'r["capture_time_s"]') s with vessel 2 a boat in a box behind gpsd; $reports reports in run.db, $(json "$boat" 'r["orders_accepted"]') orders"
