#!/usr/bin/env bash
# Issue 12 (d): bad NMEA into every NMEA input of the chain. The boat box writes a burst of
# bad sentences into gpsd's line (a checksum error, a truncated sentence, latitude 95,
# hour 25, heading 400, line noise); bad orders (the same kinds) are sent to the boat box's
# autopilot port. Each must be refused and counted; gpsd, the bridge and the boat box run
# on; no bad position reaches the world (no report refused there, the hunt runs its course).
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/gpsd_scenario.sh"
domain=64
run_dir=$scratch/run
make_gpsd_scenario "$scratch/real.yaml" 30

"$run_sh" "$scratch/real.yaml" --out "$run_dir" --domain "$domain" --external 2 --timeout 300 \
  --progress-interval 0.1 >"$scratch/run.out" 2>&1 &
launcher=$!
kill_at_exit "$launcher"
start_boat_box "$scratch/real.yaml" 2 "$gpsd_origin" "$orders_port" boat --fix-rate-hz 10 --bad-nmea-after 8
start_gpsd "$scratch/boat.gps" "$gpsd_port" gpsd
start_gpsd_bridge "$scratch/real.yaml" 2 "$gpsd_port" "$orders_port" "$domain" bridge
wait_for_line "$scratch/boat.log" "wrote 6 bad sentences into the GNSS line" "$boat_pid" "usv_boat_box"

# Bad orders straight into the boat box's autopilot line, one datagram each.
python3 - "$orders_port" <<'PY'
import socket, sys
def frame(body):
    c = 0
    for ch in body: c ^= ord(ch)
    return "$%s*%02X\r\n" % (body, c)
bad = [
    "$IIHSC,045.0,T,,M*00\r\n",            # bad_checksum
    frame("IIHSC,045.0,T,,M")[:12],         # no_checksum (truncated)
    frame("IIHSC,045.0"),                   # truncated (no T field)
    frame("PUSVT,99.00,A,,"),               # absurd_value (99 m/s)
    frame("IIHSC,400.0,T,,M"),              # absurd_value (heading 400)
    frame("PUSVT,nan,A,,"),                 # malformed_field
    "garbage\x01\x02\r\n",                  # not_a_sentence
    "$" + "A" * 100 + "*00\r\n",            # too_long
]
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
for line in bad:
    s.sendto(line.encode("latin-1"), ("127.0.0.1", int(sys.argv[1])))
PY

launcher_status=0
wait "$launcher" || launcher_status=$?
bridge_status=0
wait "$bridge_pid" || bridge_status=$?
kill -0 "$gpsd_pid" 2>/dev/null || fail "gpsd died: $(tail -3 "$scratch/gpsd.log")"
stop_and_wait "$boat_pid" || fail "usv_boat_box did not exit cleanly: $(tail -3 "$scratch/boat.log")"
stop_and_wait "$gpsd_pid" || true
((launcher_status == 0)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"
((bridge_status == 0)) || fail "usv_gpsd_bridge exited $bridge_status: $(tail -5 "$scratch/bridge.log")"

boat=$scratch/boat.json
expect_json "$boat" 'r["bad_sentences_written"]' 6
# The bad orders, each refused under its kind (the truncated checksum-less one and the
# cut sentence both count as no_checksum / truncated as the parser sees them).
expect_json "$boat" 'r["orders_rejected"]["bad_checksum"]' 1
expect_json "$boat" 'r["orders_rejected"]["no_checksum"]' 1
expect_json "$boat" 'r["orders_rejected"]["truncated"]' 1
expect_json "$boat" 'r["orders_rejected"]["absurd_value"]' 2
expect_json "$boat" 'r["orders_rejected"]["malformed_field"]' 1
expect_json "$boat" 'r["orders_rejected"]["not_a_sentence"]' 1
expect_json "$boat" 'r["orders_rejected"]["too_long"]' 1
expect_json "$boat" 'r["orders_accepted"] > 50' True
# gpsd dropped the bad fixes: no report of vessel 2 was refused by the world, and vessel 2
# stayed in the hunt.
expect_json "$run_dir/result.json" 'r["external_vessels"]["rejected_reports"]["total"]' 0
expect_json "$run_dir/result.json" '[v["status"] for v in r["vessels"] if v["id"] == 2]' "['active']"
python3 - "$run_dir/run.db" <<'PY' || fail "a report of vessel 2 lies far from the boat's track"
import math, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = db.execute("select lat_deg, lon_deg from vessel_report where vessel_id = 2").fetchall()
far = [r for r in rows if abs(r[0] - 43.25) > 0.01 or abs(r[1] - 5.30) > 0.01]
print(f"{len(rows)} reports of vessel 2, {len(far)} more than 0.01 deg from the origin")
sys.exit(0 if rows and not far else 1)
PY
pass "bad NMEA refused and counted: 6 bad sentences into gpsd dropped, 8 bad orders counted by kind; nothing crashed"
