# Shared by the system tests: paths, a scratch folder, and checks that read the run folder.
# Each test runs inside deploy/isolated.sh (its own loopback-only network and /dev/shm).
set -euo pipefail

source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_dir=${BUILD_DIR:-$source_dir/build}/bin
run_sh=$source_dir/deploy/run.sh
scratch=$(mktemp -d "${TMPDIR:-/tmp}/usv-system-XXXXXX")
# Background processes a test starts (kill_at_exit PID) are stopped when it ends, pass or fail.
background_pids=()
kill_at_exit() { background_pids+=("$@"); }
# Keep the run folders of a failed test for inspection; the path is printed.
trap 'status=$?; for p in "${background_pids[@]}"; do kill "$p" 2>/dev/null || true; done
      if ((status == 0)); then rm -rf "$scratch"; else echo "kept run folders in $scratch"; fi' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { echo "ok: $*"; }

# json FILE EXPRESSION: evaluates a Python expression on the parsed file, bound to `r`.
json() { python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"; }

expect_json() {  # expect_json FILE EXPRESSION EXPECTED
  local got
  got=$(json "$1" "$2") || fail "cannot read $2 from $1"
  [[ "$got" == "$3" ]] || fail "$1: $2 is '$got', expected '$3'"
}

all_exited_zero() {  # all_exited_zero RUN_DIR [EXCEPT_LABEL]
  local bad
  bad=$(python3 - "$1/processes.json" "${2:-}" <<'PY'
import json, sys
procs = json.load(open(sys.argv[1]))
print(" ".join(f"{k}={v['exit_code']}" for k, v in procs.items() if k != sys.argv[2] and v["exit_code"] != 0))
PY
)
  [[ -z "$bad" ]] || fail "processes that did not exit 0: $bad (logs in $1)"
}

# A copy of a shipped scenario with some top-level sections replaced, for short runs.
scenario_variant() {  # scenario_variant SOURCE DEST PYTHON_EDIT (edits the dict `s`)
  python3 - "$1" "$2" "$3" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
exec(sys.argv[3])
yaml.safe_dump(s, open(sys.argv[2], "w"), sort_keys=False)
PY
}

# wait_for_sim_time RUN_DIR SECONDS LAUNCHER_PID: until the world's progress passes SECONDS of
# sim time (give run.sh --progress-interval 0.1); fails if the run ends first.
wait_for_sim_time() {
  local run_dir=$1 seconds=$2 launcher=$3
  while :; do
    if [[ -f "$run_dir/world.log" ]] && awk -v s="$seconds" '$1 == "t=" && $2 + 0 >= s { found = 1 } END { exit !found }' "$run_dir/world.log"; then
      return 0
    fi
    kill -0 "$launcher" 2>/dev/null || fail "the run ended before ${seconds} s of sim time"
    sleep 0.1
  done
}

pid_in_run() {  # pid_in_run RUN_DIR LABEL: the newest PID run.sh started for LABEL (pids.txt)
  awk -v l="$2" '$1 == l { p = $2 } END { print p }' "$1/pids.txt"
}

# ---- the real-boat chain (docs/bridges.md): boat in a box -> gpsd -> usv_gpsd_bridge -------
# Every port is on 127.0.0.1 inside the test's own network namespace.

wait_for_file() {  # wait_for_file PATH PID WHAT: until PATH exists; fails if PID ends first
  while [[ ! -e "$1" ]]; do
    kill -0 "$2" 2>/dev/null || fail "$3 ended before $1 appeared"
    sleep 0.05
  done
}

wait_for_line() {  # wait_for_line FILE PATTERN PID WHAT: until FILE has a line matching PATTERN
  while ! grep -qE -- "$2" "$1" 2>/dev/null; do
    kill -0 "$3" 2>/dev/null || fail "$4 ended before printing '$2' (log $1)"
    sleep 0.1
  done
}

# start_boat_box SCENARIO ID ORIGIN ORDERS_PORT NAME [FLAGS...]: usv_boat_box for vessel ID,
# its GNSS pty linked at $scratch/NAME.gps, orders on udp 127.0.0.1:ORDERS_PORT, its log
# $scratch/NAME.log and report $scratch/NAME.json (written when it is stopped). Sets boat_pid.
start_boat_box() {
  local scenario=$1 id=$2 origin=$3 port=$4 name=$5
  shift 5
  "$bin_dir/usv_boat_box" --scenario "$scenario" --id "$id" --origin "$origin" --gps-link "$scratch/$name.gps" \
    --orders "udp:$port" --report "$scratch/$name.json" "$@" >"$scratch/$name.log" 2>&1 &
  boat_pid=$!
  kill_at_exit "$boat_pid"
  wait_for_file "$scratch/$name.gps" "$boat_pid" "usv_boat_box"
}

# start_gpsd GPS_LINK PORT NAME: a real gpsd reading the pty, listening on 127.0.0.1:PORT only
# (gpsd without -G), read-only on the device (-b), its control socket in the scratch folder.
# Sets gpsd_pid.
start_gpsd() {
  local device
  device=$(readlink -f "$1")
  gpsd -N -n -b -S "$2" -F "$scratch/$3.sock" "$device" >"$scratch/$3.log" 2>&1 &
  gpsd_pid=$!
  kill_at_exit "$gpsd_pid"
}

# start_gpsd_bridge SCENARIO ID GPSD_PORT ORDERS_PORT DOMAIN NAME [FLAGS...]: usv_gpsd_bridge,
# log $scratch/NAME.log, latency and counters $scratch/NAME.json. Sets bridge_pid.
start_gpsd_bridge() {
  local scenario=$1 id=$2 gpsd_port=$3 orders_port=$4 domain=$5 name=$6
  shift 6
  "$bin_dir/usv_gpsd_bridge" --scenario "$scenario" --id "$id" --gpsd "127.0.0.1:$gpsd_port" \
    --autopilot "udp:$orders_port" --domain "$domain" --latency-json "$scratch/$name.json" "$@" \
    >"$scratch/$name.log" 2>&1 &
  bridge_pid=$!
  kill_at_exit "$bridge_pid"
}

# stop_and_wait PID: SIGTERM, then the exit status (0 when it exited cleanly on it).
stop_and_wait() {
  kill -TERM "$1" 2>/dev/null || true
  local status=0
  wait "$1" || status=$?
  return "$status"
}

# expect_separation_floor RESULT_JSON SCENARIO_YAML: no two USV hulls of the run came
# closer than half of the scenario's hunt.min_vessel_separation_m (12 m when unset).
expect_separation_floor() {
  python3 - "$1" "$2" <<'PY' || fail "$1: USVs came closer than half of min_vessel_separation_m"
import json, sys, yaml
r = json.load(open(sys.argv[1]))
floor = 0.5 * float(((yaml.safe_load(open(sys.argv[2])) or {}).get("hunt") or {}).get("min_vessel_separation_m", 12.0))
least = r["least_vessel_separation_m"]
vv = r["collisions_by_kind"]["vessel-vessel"]
print(f"least USV-USV hull distance {least} m (floor {floor} m), vessel-vessel collisions {vv}")
sys.exit(0 if vv == 0 and (least is None or least >= floor) else 1)
PY
}
