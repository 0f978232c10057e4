#!/usr/bin/env bash
# Issue 12 (c): the boat in a box loses its GNSS fix mid-run (GGA quality 0, RMC status V,
# no HDT). gpsd must report no fix; usv_gpsd_bridge must stop the boat with an explicit stop
# order (fix-lost), say so, and send no more reports; the world then marks vessel 2 stale.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/gpsd_scenario.sh"
domain=63
run_dir=$scratch/run
make_gpsd_scenario "$scratch/real.yaml" 40

"$run_sh" "$scratch/real.yaml" --out "$run_dir" --domain "$domain" --external 2 --timeout 300 \
  --progress-interval 0.1 >"$scratch/run.out" 2>&1 &
launcher=$!
kill_at_exit "$launcher"
start_boat_box "$scratch/real.yaml" 2 "$gpsd_origin" "$orders_port" boat --fix-rate-hz 10 --lost-link-s 30
start_gpsd "$scratch/boat.gps" "$gpsd_port" gpsd
start_gpsd_bridge "$scratch/real.yaml" 2 "$gpsd_port" "$orders_port" "$domain" bridge

# Under way on the bridge's orders first; then the fix goes (SIGUSR1 toggles it).
wait_for_line "$scratch/boat.log" " underway orders=[1-9]" "$boat_pid" "usv_boat_box"
wait_for_sim_time "$run_dir" 12 "$launcher"
kill -USR1 "$boat_pid"
wait_for_line "$scratch/bridge.log" "stop order sent to the autopilot \(fix-lost\)" "$bridge_pid" "usv_gpsd_bridge"
wait_for_line "$scratch/boat.log" "stop order \(fix-lost\)" "$boat_pid" "usv_boat_box"

launcher_status=0
wait "$launcher" || launcher_status=$?
bridge_status=0
wait "$bridge_pid" || bridge_status=$?
stop_and_wait "$boat_pid" || fail "usv_boat_box did not exit cleanly: $(tail -3 "$scratch/boat.log")"
stop_and_wait "$gpsd_pid" || true
((bridge_status == 0)) || fail "usv_gpsd_bridge exited $bridge_status: $(tail -5 "$scratch/bridge.log")"
((launcher_status == 0 || launcher_status == 5)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"

grep -q "gpsd reports no fix: stopping the boat" "$scratch/bridge.log" || fail "the bridge did not say the fix was lost"
bridge=$scratch/bridge.json
expect_json "$bridge" 'r["stops_by_reason"].get("fix-lost", 0) >= 1' True
boat=$scratch/boat.json
expect_json "$boat" 'r["stop_orders"] >= 1' True
expect_json "$boat" 'r["fixes_without_fix"] > 0' True
expect_json "$boat" 'r["lost_link_stops"]' 0     # the bridge's stop order came first
expect_json "$boat" 'r["final_speed_mps"] < 0.5' True
expect_json "$boat" 'sum(r["orders_rejected"].values())' 0
# No report while the fix was lost: the world saw vessel 2 go stale.
expect_json "$run_dir/result.json" 'r["external_vessels"]["vessels"][0]["times_stale"] >= 1' True
pass "fix lost: the bridge stopped the boat (fix-lost) and said so; the boat box halted at $(json "$boat" '"%.2f" % r["final_speed_mps"]') m/s"
