#!/usr/bin/env bash
# boat_in_a_box.sh [flags] [-- run.sh flags]: the worked example of docs/bridges.md. Plays a
# hunt in which one vessel is a "real" boat: usv_boat_box (the boat: 3-DOF model, GNSS and
# compass as NMEA into a pty), a real gpsd reading that pty, and usv_gpsd_bridge (gpsd ->
# usv/vessel_report, assignment -> NMEA orders back to the boat), next to deploy/run.sh
# playing the rest of the fleet. Everything talks over 127.0.0.1 only.
set -euo pipefail

deploy_dir=$(cd "$(dirname "$0")" && pwd)
source_dir=$(dirname "$deploy_dir")
bin_dir=${BUILD_DIR:-$source_dir/build}/bin
scenario=$deploy_dir/scenarios/boat_in_a_box.yaml
id=2
gpsd_port=29470
orders_port=29480
domain=7
out=""
run_args=()

usage() {
  cat <<USAGE
usage: deploy/boat_in_a_box.sh [--scenario FILE] [--id N] [--domain N] [--out DIR]
                               [--gpsd-port N] [--orders-port N] [-- RUN_SH_FLAGS...]

Plays SCENARIO (default deploy/scenarios/boat_in_a_box.yaml) with vessel N (default 2, which
must be 'source: external' there) played by usv_boat_box behind a real gpsd and
usv_gpsd_bridge, on this host's loopback (run.sh --host-network). Flags after -- go to
run.sh, e.g. -- --view to watch it live in a browser (docs/viewer.md).
Leaves the run folder (printed), plus boat.log, boat.json, gpsd.log, bridge.log and
bridge.json (the fix-to-order latency) in DIR/boat/. Exits with run.sh's exit code.
USAGE
}

while (($#)); do
  case $1 in
    --scenario) scenario=$2; shift 2 ;;
    --id) id=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --gpsd-port) gpsd_port=$2; shift 2 ;;
    --orders-port) orders_port=$2; shift 2 ;;
    --help|-h) usage; exit 0 ;;
    --) shift; run_args=("$@"); break ;;
    *) echo "boat_in_a_box.sh: unknown flag '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
for b in usv_boat_box usv_gpsd_bridge usv_world; do
  [[ -x "$bin_dir/$b" ]] || { echo "boat_in_a_box.sh: $bin_dir/$b missing: run ./deploy/setup.sh first" >&2; exit 2; }
done
command -v gpsd >/dev/null || { echo "boat_in_a_box.sh: gpsd missing (Debian package gpsd; ./deploy/setup.sh installs it)" >&2; exit 2; }
[[ -n "$out" ]] || out=$source_dir/runs/boat_in_a_box-$(date +%Y%m%d-%H%M%S)
mkdir -p "$out/boat"
chain=$out/boat
origin=$(python3 -c '
import sys, yaml
o = (yaml.safe_load(open(sys.argv[1])).get("map") or {}).get("origin")
print("%s,%s" % (o["lat_deg"], o["lon_deg"]) if o else "")' "$scenario")
[[ -n "$origin" ]] || { echo "boat_in_a_box.sh: $scenario has no map.origin (a GNSS fix needs one)" >&2; exit 2; }

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
trap 'exit 130' INT TERM

echo "boat_in_a_box: run.sh $scenario --external $id (the rest of the fleet)"
"$deploy_dir/run.sh" "$scenario" --host-network --external "$id" --domain "$domain" --out "$out/run" "${run_args[@]}" &
run_pid=$!
pids+=("$run_pid")

echo "boat_in_a_box: usv_boat_box (vessel $id), orders on udp 127.0.0.1:$orders_port"
"$bin_dir/usv_boat_box" --scenario "$scenario" --id "$id" --origin "$origin" --gps-link "$chain/boat.gps" \
  --orders "udp:$orders_port" --fix-rate-hz 10 --report "$chain/boat.json" >"$chain/boat.log" 2>&1 &
boat_pid=$!
pids+=("$boat_pid")
while [[ ! -e "$chain/boat.gps" ]]; do
  kill -0 "$boat_pid" 2>/dev/null || { echo "boat_in_a_box.sh: usv_boat_box failed: $(tail -3 "$chain/boat.log")" >&2; exit 1; }
  sleep 0.05
done

echo "boat_in_a_box: gpsd on 127.0.0.1:$gpsd_port reading $(readlink -f "$chain/boat.gps")"
gpsd -N -n -b -S "$gpsd_port" -F "$chain/gpsd.sock" "$(readlink -f "$chain/boat.gps")" >"$chain/gpsd.log" 2>&1 &
gpsd_pid=$!
pids+=("$gpsd_pid")

echo "boat_in_a_box: usv_gpsd_bridge (log $chain/bridge.log)"
"$bin_dir/usv_gpsd_bridge" --scenario "$scenario" --id "$id" --gpsd "127.0.0.1:$gpsd_port" \
  --autopilot "udp:$orders_port" --domain "$domain" --latency-json "$chain/bridge.json" >"$chain/bridge.log" 2>&1 &
bridge_pid=$!
pids+=("$bridge_pid")

status=0
wait "$run_pid" || status=$?
wait "$bridge_pid" || true
kill -TERM "$boat_pid" "$gpsd_pid" 2>/dev/null || true
wait "$boat_pid" "$gpsd_pid" 2>/dev/null || true
grep -E "stop order|fix-to-order" "$chain/bridge.log" || true
grep -E "stop order|lost-link|fix-to-order" "$chain/boat.log" || true
echo "boat_in_a_box: run folder $out/run, the boat's chain in $chain (run.sh exit $status)"
exit "$status"
