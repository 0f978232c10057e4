#!/usr/bin/env bash
# run.sh SCENARIO [flags]: plays one hunt with real processes (world, coordinator, one agent
# per USV), prints the world's progress, stops everything at the end, writes a run folder.
set -euo pipefail

usage() {
  cat <<USAGE
usage: deploy/run.sh SCENARIO [--out DIR] [--domain N] [--timeout SECONDS] [--host-network]
                     [--external ID[,ID...]] [--no-record] [--view] [--view-port N]
                     [--progress-interval SECONDS]

Starts usv_recorder, usv_world, usv_coordinator and one usv_agent per vessel of SCENARIO, prints the
world's progress (sim time, phase, distances), and stops every process when the hunt ends
(captured, escaped, time limit) or on Ctrl-C, with SIGTERM then SIGKILL after a grace time.

  --out DIR          run folder (default: runs/<scenario>-<date>-<time>)
  --domain N         DDS domain id, 0..232 (default: \$USV_DDS_DOMAIN or 0)
  --timeout SECONDS  wall-clock limit for the whole run (default: 900)
  --host-network     run on this host's loopback instead of a private network namespace
                     (lets a bridge on this host join; DDS still stays on 127.0.0.1)
  --external IDS     start no agent for these vessel ids (comma-separated): a bridge (a
                     real boat, a test program) answers for them over DDS on the same
                     domain and profile; in lock-step the world waits for its commands
                     (docs/topics.md, section 6)
  --no-record        do not start usv_recorder (no run.db)
  --view             start usv_viewer: the hunt live in a browser, at the printed address
                     on 127.0.0.1 (it reads run.db, so it runs on this host even when the
                     run is isolated); docs/viewer.md
  --view-port N      the viewer's port (default: 8765)
  --progress-interval SECONDS
                     wall time between the world's progress lines (default: 1)
  --help             this text

The run folder holds result.json, trajectory.csv, distances.csv, assignments.csv, run.db
(every topic, docs/recording.md), processes.json and each process's log.
Environment: BUILD_DIR (default build/), USV_DDS_PROFILE (default deploy/profiles/localhost.xml).
USAGE
}

deploy_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source_dir=$(dirname "$deploy_dir")
bin_dir=${BUILD_DIR:-$source_dir/build}/bin

scenario=""
out_dir=""
domain=${USV_DDS_DOMAIN:-0}
wall_timeout=900
host_network=0
external=""
record=1
progress_interval=1
view=0
view_port=8765
original_args=("$@")
while (($#)); do
  case "$1" in
    --help|-h) usage; exit 0 ;;
    --out) out_dir=${2:?--out needs a folder}; shift 2 ;;
    --out=*) out_dir=${1#*=}; shift ;;
    --domain) domain=${2:?--domain needs a number}; shift 2 ;;
    --domain=*) domain=${1#*=}; shift ;;
    --timeout) wall_timeout=${2:?--timeout needs seconds}; shift 2 ;;
    --timeout=*) wall_timeout=${1#*=}; shift ;;
    --host-network) host_network=1; shift ;;
    --external) external=${2:?--external needs vessel ids}; shift 2 ;;
    --external=*) external=${1#*=}; shift ;;
    --no-record) record=0; shift ;;
    --progress-interval) progress_interval=${2:?--progress-interval needs seconds}; shift 2 ;;
    --progress-interval=*) progress_interval=${1#*=}; shift ;;
    --view) view=1; shift ;;
    --view-port) view_port=${2:?--view-port needs a number}; shift 2 ;;
    --view-port=*) view_port=${1#*=}; shift ;;
    --*) echo "run.sh: unknown flag $1 (see --help)" >&2; exit 2 ;;
    *) [[ -z "$scenario" ]] || { echo "run.sh: one scenario only (got '$scenario' and '$1')" >&2; exit 2; }
       scenario=$1; shift ;;
  esac
done
[[ -n "$scenario" ]] || { usage >&2; exit 2; }
[[ -f "$scenario" ]] || { echo "run.sh: scenario file '$scenario' not found" >&2; exit 2; }
[[ "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ]] || { echo "run.sh: --domain must be 0..232, got '$domain'" >&2; exit 2; }
[[ -z "$external" || "$external" =~ ^[0-9]+(,[0-9]+)*$ ]] || { echo "run.sh: --external takes vessel ids separated by commas, got '$external'" >&2; exit 2; }
[[ "$wall_timeout" =~ ^[0-9]+$ && "$wall_timeout" -ge 1 ]] || { echo "run.sh: --timeout must be whole seconds >= 1" >&2; exit 2; }
[[ "$progress_interval" =~ ^[0-9]+(\.[0-9]+)?$ ]] || { echo "run.sh: --progress-interval must be seconds >= 0, got '$progress_interval'" >&2; exit 2; }
[[ "$view_port" =~ ^[0-9]+$ && "$view_port" -ge 1 && "$view_port" -le 65535 ]] || { echo "run.sh: --view-port must be 1..65535, got '$view_port'" >&2; exit 2; }
((view == 0 || record)) || { echo "run.sh: --view shows the run log: it cannot go with --no-record" >&2; exit 2; }
for b in usv_world usv_coordinator usv_agent usv_scenario usv_recorder usv_viewer; do
  [[ -x "$bin_dir/$b" ]] || { echo "run.sh: $bin_dir/$b not found; run deploy/setup.sh first" >&2; exit 2; }
done

# Unless asked otherwise, run in a private network namespace (loopback only). Inside one
# already (only lo exists), there is nothing to do.
only_loopback() { [[ "$(ip -o link show | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }')" == "lo" ]]; }
isolate=0
if ((host_network == 0)) && ! only_loopback; then
  if [[ -n "$external" ]]; then
    echo "run.sh: --external without --host-network: the run is isolated, only a bridge started inside it can join" >&2
  fi
  ((view)) || exec "$deploy_dir/isolated.sh" "$deploy_dir/run.sh" "${original_args[@]}"
  isolate=1
fi

# Reject a bad scenario before anything starts: the message names the key.
vessel_ids=$("$bin_dir/usv_scenario" --scenario "$scenario" --vessel-ids) || exit 2
declare -A is_external=()
for id in ${external//,/ }; do
  [[ " $vessel_ids " == *" $id "* ]] || { echo "run.sh: --external $id is not a vessel of $scenario (vessels: $vessel_ids)" >&2; exit 2; }
  is_external[$id]=1
done
name=$(basename "$scenario" .yaml)
out_dir=${out_dir:-$source_dir/runs/$name-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out_dir"
out_dir=$(cd "$out_dir" && pwd)
# An older run's log would show in the viewer until the recorder replaces it.
rm -f "$out_dir/result.json" "$out_dir/processes.json" "$out_dir/run.db" "$out_dir/run.db-wal" "$out_dir/run.db-shm"

start_viewer() {  # the viewer, in the background; its pid in viewer_pid; fails if it cannot listen
  "$bin_dir/usv_viewer" --run "$out_dir" --port "$view_port" --exit-after-end 2 >"$out_dir/viewer.log" 2>&1 &
  viewer_pid=$!
  sleep 0.3
  if ! kill -0 "$viewer_pid" 2>/dev/null; then
    echo "run.sh: the viewer did not start: $(tail -n 1 "$out_dir/viewer.log")" >&2
    exit 1
  fi
  echo "view: http://127.0.0.1:$view_port/ (replay later: $bin_dir/usv_viewer --run $out_dir --port $view_port)"
}

if ((isolate)); then
  # The viewer reads only the run log, so it stays here, on this host's 127.0.0.1 where a
  # browser reaches it, while the run goes into the namespace.
  start_viewer
  trap : INT  # Ctrl-C reaches the run inside, which stops; then the viewer is stopped
  status=0
  USV_VIEWER_OUTSIDE=1 "$deploy_dir/isolated.sh" "$deploy_dir/run.sh" "${original_args[@]}" --out "$out_dir" || status=$?
  for _ in $(seq 50); do kill -0 "$viewer_pid" 2>/dev/null || break; sleep 0.1; done
  kill -TERM "$viewer_pid" 2>/dev/null || true
  wait "$viewer_pid" 2>/dev/null || true
  exit "$status"
fi

export USV_DDS_DOMAIN=$domain
declare -A pid_of=()
declare -A exit_of=()
names=()

start() {  # start NAME BINARY ARGS...
  local label=$1; shift
  "$@" >"$out_dir/$label.log" 2>&1 &
  pid_of[$label]=$!
  names+=("$label")
  echo "$label ${pid_of[$label]}" >>"$out_dir/pids.txt"
}

alive() { kill -0 "$1" 2>/dev/null; }

reap() {  # reap NAME: records the exit code of a finished process
  local label=$1 status=0
  [[ -n "${exit_of[$label]:-}" ]] && return 0
  wait "${pid_of[$label]}" 2>/dev/null || status=$?
  exit_of[$label]=$status
}

stop_all() {  # SIGTERM, a grace period, then SIGKILL for what is left
  local grace=${1:-5} label deadline
  for label in "${names[@]}"; do alive "${pid_of[$label]}" && kill -TERM "${pid_of[$label]}" 2>/dev/null || true; done
  deadline=$((SECONDS + grace))
  for label in "${names[@]}"; do
    while alive "${pid_of[$label]}" && ((SECONDS < deadline)); do sleep 0.1; done
    if alive "${pid_of[$label]}"; then
      echo "run.sh: $label did not stop in ${grace} s; killing it" >&2
      kill -KILL "${pid_of[$label]}" 2>/dev/null || true
    fi
    reap "$label"
  done
}

interrupted=0
on_signal() { interrupted=1; }
trap on_signal INT TERM

: >"$out_dir/pids.txt"
echo "run: scenario $scenario, vessels [$vessel_ids], domain $domain, folder $out_dir"
if ((${#is_external[@]})); then
  echo "run: no agent for vessel(s) ${external//,/ }: a bridge must answer for them on domain $domain"
fi
if ((view)) && [[ -z "${USV_VIEWER_OUTSIDE:-}" ]]; then
  start_viewer
  pid_of[viewer]=$viewer_pid
  names+=(viewer)
  echo "viewer $viewer_pid" >>"$out_dir/pids.txt"
fi
if ((record)); then
  # First, so that it hears every topic from the first sample on.
  start recorder "$bin_dir/usv_recorder" --scenario "$scenario" --out "$out_dir"
  sleep 0.05
fi
start world "$bin_dir/usv_world" --scenario "$scenario" --out "$out_dir" --progress-interval "$progress_interval"
# A small stagger: many participants created at the same instant contend for SHM locks.
sleep 0.05
start coordinator "$bin_dir/usv_coordinator" --scenario "$scenario" --out "$out_dir"
for id in $vessel_ids; do
  [[ -z "${is_external[$id]:-}" ]] || continue
  sleep 0.05
  start "agent_$id" "$bin_dir/usv_agent" --scenario "$scenario" --id "$id"
done

tail -n +1 -F "$out_dir/world.log" --pid="${pid_of[world]}" 2>/dev/null | sed -u 's/^/  /' &
tail_pid=$!

deadline=$((SECONDS + wall_timeout))
while alive "${pid_of[world]}" && ((interrupted == 0)) && ((SECONDS < deadline)); do sleep 0.2; done
reason="finished"
if ((interrupted)); then reason="interrupted"; elif alive "${pid_of[world]}"; then reason="wall-clock timeout"; fi
if [[ $reason != finished ]]; then
  echo "run.sh: $reason; stopping the run" >&2
  kill -TERM "${pid_of[world]}" 2>/dev/null || true
fi
# The world has written its result (or been told to); the others see RunStatus.finished
# and exit on their own within the grace time.
for label in "${names[@]}"; do
  grace_end=$((SECONDS + 10))
  while alive "${pid_of[$label]}" && ((SECONDS < grace_end)); do sleep 0.1; done
done
stop_all 5
kill "$tail_pid" 2>/dev/null || true
wait "$tail_pid" 2>/dev/null || true

# Without isolation, SHM segments of a killed process would stay in /dev/shm.
if ((host_network)) && command -v fastdds >/dev/null; then fastdds shm clean >/dev/null 2>&1 || true; fi

{
  echo "{"
  sep=""
  for label in "${names[@]}"; do
    printf '%s  "%s": {"pid": %s, "exit_code": %s}' "$sep" "$label" "${pid_of[$label]}" "${exit_of[$label]}"
    sep=$',\n'
  done
  printf '\n}\n'
} >"$out_dir/processes.json"

if [[ ! -f "$out_dir/result.json" ]]; then
  printf '{\n  "outcome": "failed",\n  "failure": "the world wrote no result (%s, exit code %s)"\n}\n' \
    "$reason" "${exit_of[world]}" >"$out_dir/result.json"
fi

failed=()
for label in "${names[@]}"; do [[ "${exit_of[$label]}" == 0 ]] || failed+=("$label=${exit_of[$label]}"); done
echo "run: $reason; result $out_dir/result.json"
if ((${#failed[@]})); then echo "run: processes that did not exit 0: ${failed[*]}" >&2; fi
((interrupted)) && exit 130
[[ "${exit_of[world]}" == 0 && $reason == finished ]] || exit 1
exit 0
