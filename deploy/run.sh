#!/usr/bin/env bash
# run.sh SCENARIO [flags]: plays one hunt with real processes (world, coordinator, one agent
# per USV), prints the world's progress, watches every process, stops everything at the end,
# writes a run folder and says with its exit code whether the run can be trusted.
set -euo pipefail
# The whole script is one block, read before it runs: editing run.sh during a run (a merge, a
# checkout) cannot change the run.
{

# Exit codes (docs/deploy.md, "run.sh exit codes"); run_verdict.py decides 0 and 3-6.
readonly EXIT_ERROR=1 EXIT_BAD_INPUT=2 EXIT_OUT_IN_USE=7 EXIT_INTERRUPTED=130

usage() {
  cat <<USAGE
usage: deploy/run.sh SCENARIO [--out DIR] [--force] [--domain N] [--timeout SECONDS]
                     [--host-network] [--external ID[,ID...]] [--expect-readers N] [--no-record]
                     [--view] [--view-port N] [--view-linger SECONDS]
                     [--progress-interval SECONDS] [--discovery auto|simple|server]
                     [--standby-coordinator] [--secure [--pki DIR]]

Starts usv_recorder, usv_world, usv_coordinator and one usv_agent per vessel of SCENARIO, prints the
world's progress (sim time, phase, distances), watches every process, and stops them all when
the hunt ends (captured, escaped, time limit), when the world dies, or on Ctrl-C: SIGTERM to
all, one grace period for all together, then SIGKILL. A coordinator that dies is restarted
with the same arguments (up to 3 times); a recorder that dies ends the run.

  --out DIR          run folder (default: runs/<scenario>-<date>-<time>); locked while the run
                     plays (DIR/run.lock); a folder holding another run is refused
  --force            play into an --out folder that holds another run (its files are replaced)
  --domain N         DDS domain id, 0..232 (default: \$USV_DDS_DOMAIN or 0)
  --timeout SECONDS  wall-clock limit for the whole run (default: 900); past it the run is failed
  --host-network     run on this host's loopback instead of a private network namespace
                     (lets a bridge on this host join; DDS still stays on 127.0.0.1)
  --external IDS     start no agent for these vessel ids (comma-separated; the scenario's
                     "source: external" vessels are added by themselves): a bridge (a
                     real boat, a test program) answers for them over DDS on the same
                     domain and profile; in lock-step the world waits for its commands
                     (docs/topics.md, section 6)
  --expect-readers N the first tick also waits for N usv/fleet_state readers that run.sh does
                     not start (a bridge's, a tool's), up to simulation.startup_timeout_s: one
                     that matches later finds only the last 128 ticks (default: 0)
  --no-record        do not start usv_recorder (no run.db)
  --view             start usv_viewer: the hunt live in a browser, at the printed address
                     on 127.0.0.1 (it reads run.db, so it runs on this host even when the
                     run is isolated); it stays up after the run until Ctrl-C; docs/viewer.md
  --view-port N      the viewer's port (default: 8765)
  --view-linger SECONDS
                     with --view: keep the viewer up this long after the run, then exit
                     (default: until Ctrl-C)
  --progress-interval SECONDS
                     wall time between the world's progress lines (default: 1)
  --discovery MODE   how the run's participants find each other: simple (multicast on
                     loopback, the profile's own), server (run.sh starts a Fast DDS discovery
                     server on 127.0.0.1:11811 and every process uses
                     deploy/profiles/discovery_server.xml), auto (default: server from
                     $discovery_server_from_vessels vessels on, when the run is isolated and USV_DDS_PROFILE is
                     not set; simple otherwise). docs/deploy.md says why
  --standby-coordinator
                     also start a hot-standby usv_coordinator (--standby): it computes the
                     same hunt in the shadow and takes over when the coordinator dies,
                     which is then not restarted (docs/deploy.md, "Hot-standby coordinator")
  --secure           DDS-Security (deploy/profiles/secure.xml): every process authenticated by
                     its certificate, its permissions least-privilege, every topic encrypted;
                     the PKI is made on first use (deploy/pki.sh) in --pki DIR or else in the
                     run folder's pki/ (docs/security.md)
  --pki DIR          with --secure: the PKI folder to use (made or completed if needed)
  --help             this text

Exit codes:
  0    the run completed (captured, escaped, timeout) and is valid
  1    run.sh itself could not go on (e.g. the viewer could not start)
  2    bad input: a flag, the scenario file, or a missing binary (or usv_world refused it)
  3    the run failed: result.json outcome "failed" (the world died, gave a failure, or the
       wall-clock limit passed)
  4    a process crashed or was killed by someone other than run.sh (the coordinator
       restarted, an agent killed: its vessel lost)
  5    a vessel was lost although its agent ran to the end (or an external vessel was lost)
  6    data lost: the recorder lost samples (exit code 3) or died, run.db missing or short
  7    the --out folder is in use by another run.sh or holds another run (see --force)
  125  the private namespaces could not be set up (deploy/isolated.sh)
  130  interrupted (Ctrl-C / SIGTERM)
When several apply: 130, then 2, 3, 6, 4, 5. result.json then also holds "valid" (exit code 0),
"invalid_reasons" (every reason found), "exit_code" and "faults" (what run.sh saw happen:
processes that ended during the run, restarts, kills).

The run folder holds result.json, trajectory.csv, distances.csv, assignments.csv, run.db
(every topic, docs/recording.md), processes.json (host PIDs and exit codes), pids.txt (the
PIDs as seen by run.sh, inside the namespace) and each process's log.
Environment: BUILD_DIR (default build/), USV_DDS_PROFILE (default deploy/profiles/localhost.xml).
USAGE
}

deploy_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source_dir=$(dirname "$deploy_dir")
bin_dir=${BUILD_DIR:-$source_dir/build}/bin
verdict_py=$deploy_dir/run_verdict.py

scenario=""
out_dir=""
force=0
domain=${USV_DDS_DOMAIN:-0}
wall_timeout=900
host_network=0
external=""
record=1
progress_interval=1
view=0
view_port=8765
view_linger=""
discovery=auto
# From this fleet size on, discovery through a server is faster than the simple protocol
# (measured: docs/deploy.md, "Many vessels").
discovery_server_from_vessels=24
standby_coordinator=0
extra_readers=0
secure=0
pki_dir=""
original_args=("$@")
bad_input() { echo "run.sh: $*" >&2; exit "$EXIT_BAD_INPUT"; }
while (($#)); do
  case "$1" in
    --help|-h) usage; exit 0 ;;
    --out) out_dir=${2:?--out needs a folder}; shift 2 ;;
    --out=*) out_dir=${1#*=}; shift ;;
    --force) force=1; shift ;;
    --domain) domain=${2:?--domain needs a number}; shift 2 ;;
    --domain=*) domain=${1#*=}; shift ;;
    --timeout) wall_timeout=${2:?--timeout needs seconds}; shift 2 ;;
    --timeout=*) wall_timeout=${1#*=}; shift ;;
    --host-network) host_network=1; shift ;;
    --external) external=${2:?--external needs vessel ids}; shift 2 ;;
    --external=*) external=${1#*=}; shift ;;
    --expect-readers) extra_readers=${2:?--expect-readers needs a number}; shift 2 ;;
    --expect-readers=*) extra_readers=${1#*=}; shift ;;
    --no-record) record=0; shift ;;
    --progress-interval) progress_interval=${2:?--progress-interval needs seconds}; shift 2 ;;
    --progress-interval=*) progress_interval=${1#*=}; shift ;;
    --view) view=1; shift ;;
    --standby-coordinator) standby_coordinator=1; shift ;;
    --secure) secure=1; shift ;;
    --pki) pki_dir=${2:?--pki needs a folder}; shift 2 ;;
    --pki=*) pki_dir=${1#*=}; shift ;;
    --view-port) view_port=${2:?--view-port needs a number}; shift 2 ;;
    --view-port=*) view_port=${1#*=}; shift ;;
    --view-linger) view_linger=${2:?--view-linger needs seconds}; shift 2 ;;
    --view-linger=*) view_linger=${1#*=}; shift ;;
    --discovery) discovery=${2:?--discovery needs auto, simple or server}; shift 2 ;;
    --discovery=*) discovery=${1#*=}; shift ;;
    --*) bad_input "unknown flag $1 (see --help)" ;;
    *) [[ -z "$scenario" ]] || bad_input "one scenario only (got '$scenario' and '$1')"
       scenario=$1; shift ;;
  esac
done
[[ -n "$scenario" ]] || { usage >&2; exit "$EXIT_BAD_INPUT"; }
[[ -f "$scenario" ]] || bad_input "scenario file '$scenario' not found"
[[ "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ]] || bad_input "--domain must be 0..232, got '$domain'"
[[ -z "$external" || "$external" =~ ^[0-9]+(,[0-9]+)*$ ]] || bad_input "--external takes vessel ids separated by commas, got '$external'"
[[ "$wall_timeout" =~ ^[0-9]+$ && "$wall_timeout" -ge 1 ]] || bad_input "--timeout must be whole seconds >= 1"
[[ "$extra_readers" =~ ^[0-9]+$ && "$extra_readers" -le 1000 ]] || bad_input "--expect-readers must be 0..1000, got '$extra_readers'"
[[ "$progress_interval" =~ ^[0-9]+(\.[0-9]+)?$ ]] || bad_input "--progress-interval must be seconds >= 0, got '$progress_interval'"
[[ "$view_port" =~ ^[0-9]+$ && "$view_port" -ge 1 && "$view_port" -le 65535 ]] || bad_input "--view-port must be 1..65535, got '$view_port'"
[[ -z "$view_linger" || "$view_linger" =~ ^[0-9]+(\.[0-9]+)?$ ]] || bad_input "--view-linger must be seconds >= 0, got '$view_linger'"
[[ -z "$view_linger" ]] || ((view)) || bad_input "--view-linger goes with --view"
[[ "$discovery" =~ ^(auto|simple|server)$ ]] || bad_input "--discovery must be auto, simple or server, got '$discovery'"
[[ -z "$pki_dir" ]] || ((secure)) || bad_input "--pki goes with --secure"
[[ "$discovery" != server ]] || ((secure == 0)) || bad_input "--discovery server cannot go with --secure (the secure profile has no discovery-server variant)"
((view == 0 || record)) || bad_input "--view shows the run log: it cannot go with --no-record"
for b in usv_world usv_coordinator usv_agent usv_scenario usv_recorder usv_viewer; do
  [[ -x "$bin_dir/$b" ]] || bad_input "$bin_dir/$b not found; run deploy/setup.sh first"
done

# Reject a bad scenario before anything starts: the message names the key.
vessel_ids=$("$bin_dir/usv_scenario" --scenario "$scenario" --vessel-ids) || exit "$EXIT_BAD_INPUT"
declare -A is_external=()
for id in ${external//,/ }; do
  [[ " $vessel_ids " == *" $id "* ]] || bad_input "--external $id is not a vessel of $scenario (vessels: $vessel_ids)"
  is_external[$id]=1
done
# A scenario's `source: external` vessels move on their own reports (usv/vessel_report):
# no agent for them either, as if given with --external.
for id in $("$bin_dir/usv_scenario" --scenario "$scenario" --external-ids); do
  [[ -z "${is_external[$id]:-}" ]] || continue
  is_external[$id]=1
  external=${external:+$external,}$id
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

name=$(basename "$scenario" .yaml)
out_dir=${out_dir:-$source_dir/runs/$name-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out_dir" || bad_input "cannot create the run folder '$out_dir'"
out_dir=$(cd "$out_dir" && pwd)

# One run.sh per folder: the lock is held until run.sh exits (an isolated child run.sh
# inherits it from the run.sh that started the viewer, USV_RUN_LOCK_FD).
if [[ -n "${USV_RUN_LOCK_FD:-}" ]]; then
  lock_fd=$USV_RUN_LOCK_FD
  unset USV_RUN_LOCK_FD  # for this run.sh only, not for the processes it starts
else
  exec {lock_fd}>>"$out_dir/run.lock"
  if ! flock -n "$lock_fd"; then
    echo "run.sh: $out_dir is in use: another run.sh is playing into it (it holds $out_dir/run.lock)" >&2
    exit "$EXIT_OUT_IN_USE"
  fi
  old_run=()
  for f in result.json processes.json pids.txt; do [[ -e "$out_dir/$f" ]] && old_run+=("$f"); done
  if ((${#old_run[@]})) && ((force == 0)); then
    echo "run.sh: $out_dir holds another run (${old_run[*]}); choose another --out, or add --force to replace it" >&2
    exit "$EXIT_OUT_IN_USE"
  fi
  # An older run's log would show in the viewer until the recorder replaces it.
  rm -f "$out_dir"/{result.json,processes.json,pids.txt,run.db,run.db-wal,run.db-shm}
fi

start_viewer() {  # the viewer, in the background; its pid in viewer_pid; fails if it cannot listen
  # --wait: the run log appears once the recorder is up.
  "$bin_dir/usv_viewer" --run "$out_dir" --port "$view_port" --wait 60 >"$out_dir/viewer.log" 2>&1 &
  viewer_pid=$!
  sleep 0.3
  if ! kill -0 "$viewer_pid" 2>/dev/null; then
    echo "run.sh: the viewer did not start on port $view_port: $(tail -n 1 "$out_dir/viewer.log") (another port: --view-port N)" >&2
    exit "$EXIT_ERROR"
  fi
  echo "view: http://127.0.0.1:$view_port/ (replay later: $bin_dir/usv_viewer --run $out_dir --port $view_port)"
}

# SIGKILL: a timer caught between fork and exec would otherwise run this shell's traps.
stop_timer() { [[ -z "${1:-}" ]] || { kill -KILL "$1" 2>/dev/null || true; wait "$1" 2>/dev/null || true; }; }

viewer_stop_requested=0
linger_viewer() {  # keeps the viewer (pid $1) up after the run: --view-linger S, or until Ctrl-C
  local pid=$1 timer="" ended_pid="" status=0
  trap 'viewer_stop_requested=1' INT TERM
  viewer_status=""
  if kill -0 "$pid" 2>/dev/null && ((viewer_stop_requested == 0)); then
    if [[ -n "$view_linger" ]]; then
      echo "run: the viewer stays at http://127.0.0.1:$view_port/ for $view_linger s"
      sleep "$view_linger" & timer=$!
      wait -n -p ended_pid "$pid" "$timer" || status=$?
      [[ "${ended_pid:-}" != "$pid" ]] || viewer_status=$status
      stop_timer "$timer"
    else
      echo "run: the viewer stays at http://127.0.0.1:$view_port/ until Ctrl-C"
      wait -n -p ended_pid "$pid" || status=$?  # returns on Ctrl-C (the trap) or when the viewer ends
      [[ "${ended_pid:-}" != "$pid" ]] || viewer_status=$status
    fi
  fi
  if [[ -z "$viewer_status" ]]; then
    kill -TERM "$pid" 2>/dev/null || true
    viewer_status=0
    wait "$pid" 2>/dev/null || viewer_status=$?
  fi
}

add_viewer_to_processes() {  # add_viewer_to_processes [HOST_PID]: the viewer's entry in processes.json
  [[ -f "$out_dir/processes.json" ]] || return 0
  python3 - "$out_dir/processes.json" "${1:-$viewer_pid}" "$viewer_pid" "$viewer_status" <<'PY' || true
import json, sys
path, pid, ns_pid, code = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
procs = json.load(open(path))
procs["viewer"] = {"pid": pid, "exit_code": code, "stopped_by_run_sh": "TERM"}
if ns_pid != pid:
    procs["viewer"]["namespace_pid"] = ns_pid
json.dump(procs, open(path, "w"), indent=2)
PY
}

if ((isolate)); then
  # The viewer reads only the run log, so it stays here, on this host's 127.0.0.1 where a
  # browser reaches it, while the run goes into the namespace.
  start_viewer
  trap 'viewer_stop_requested=1' INT  # Ctrl-C reaches the run inside, which stops; then the viewer
  status=0
  USV_VIEWER_OUTSIDE=1 USV_RUN_LOCK_FD=$lock_fd "$deploy_dir/isolated.sh" "$deploy_dir/run.sh" \
    "${original_args[@]}" --out "$out_dir" || status=$?
  linger_viewer "$viewer_pid"
  add_viewer_to_processes
  exit "$status"
fi

export USV_DDS_DOMAIN=$domain
if ((secure)); then
  # Every process finds its identity in the PKI by its role (world, agent-N, ...).
  pki_dir=${pki_dir:-$out_dir/pki}
  "$deploy_dir/pki.sh" --out "$pki_dir" --scenario "$scenario" >"$out_dir/pki.log" 2>&1 ||
    bad_input "cannot make the PKI in $pki_dir: $(tail -1 "$out_dir/pki.log")"
  export USV_DDS_PROFILE=$deploy_dir/profiles/secure.xml
  export USV_PKI_DIR=$(cd "$pki_dir" && pwd)
  unset USV_PKI_IDENTITY
fi
run_started=$SECONDS

# Host PIDs: isolated.sh passes an open descriptor of the host's /proc (USV_HOST_PROC_FD);
# through it "self" is the reader's host PID and NSpid maps host PIDs to ours.
host_proc=/proc
if [[ -n "${USV_HOST_PROC_FD:-}" && -r /proc/self/fd/$USV_HOST_PROC_FD/self/status ]]; then
  host_proc=/proc/self/fd/$USV_HOST_PROC_FD
fi
# The subshell reads its own status: its parent is this shell.
my_host_pid=$(while read -r key value; do [[ $key == PPid: ]] && { echo "$value"; break; }; done <"$host_proc/self/status")
[[ "$host_proc" != /proc ]] || [[ "$(awk '/^NSpid:/ { print NF }' /proc/self/status)" == 2 ]] || my_host_pid=""
ns_pid_of_host_pid() {  # the last NSpid entry (the PID in the innermost namespace) of a host PID
  local key rest
  while read -r key rest; do
    [[ $key == NSpid: ]] && { echo "${rest##*[[:space:]]}"; return 0; }
  done 2>/dev/null <"$host_proc/$1/status" || true
}
find_host_pids() {  # fills host_pid[LABEL] for every running child, in one pass over our children
  local child ns label
  [[ -n "$my_host_pid" ]] || return 0
  declare -A label_of_ns=()
  for label in "${names[@]}"; do label_of_ns[${pid_of[$label]}]=$label; done
  [[ -n "${viewer_pid:-}" ]] && label_of_ns[$viewer_pid]=viewer
  for child in $(cat "$host_proc/$my_host_pid/task/$my_host_pid/children" 2>/dev/null); do
    if [[ "$host_proc" == /proc ]]; then ns=$child; else ns=$(ns_pid_of_host_pid "$child"); fi
    [[ -n "$ns" && -n "${label_of_ns[$ns]:-}" ]] && host_pid[${label_of_ns[$ns]}]=$child
  done
  return 0
}

declare -A pid_of=() host_pid=() exit_of=() stopped_by=() ended_early=() restarts=() command_of=() service_labels=()
declare -A label_of=()
names=()
faults_file=$(mktemp "${TMPDIR:-/tmp}/run-faults-XXXXXX")
processes_file=$(mktemp "${TMPDIR:-/tmp}/run-processes-XXXXXX")
timer_pid=""
tail_pid=""
cleanup() {
  # A child killed between fork and exec may still run this trap: only run.sh itself cleans.
  [[ "$BASHPID" == "$$" ]] || return 0
  rm -f "$faults_file" "$processes_file"
  [[ -z "$timer_pid" ]] || kill -KILL "$timer_pid" 2>/dev/null || true
  [[ -z "$tail_pid" ]] || kill "$tail_pid" 2>/dev/null || true
}
trap cleanup EXIT

launch() {  # launch LABEL: (re)starts LABEL's command, its output appended to LABEL.log
  local label=$1
  eval "set -- ${command_of[$label]}"
  "$@" >>"$out_dir/$label.log" 2>&1 &
  pid_of[$label]=$!
  label_of[$!]=$label
  unset "exit_of[$label]" "stopped_by[$label]"
  echo "$label $!" >>"$out_dir/pids.txt"
}

# A process that replaces a killed one must not use shared memory: Fast DDS 2.9.1 gives it
# the killed one's SHM port while its peers keep writing into the old port they mapped, so
# it would receive nothing (deploy/profiles/localhost_udp.xml). Its peers reach it by UDP.
relaunch_without_shared_memory() {  # relaunch_without_shared_memory LABEL LOG_LINE
  local profile=${USV_DDS_PROFILE:-$deploy_dir/profiles/localhost.xml}
  local without_shm=${profile%.xml}_udp.xml
  case "$(basename "$profile")" in
    localhost.xml | secure.xml | discovery_server.xml) ;;
    *) without_shm=$profile ;;  # multihost.xml has no SHM; a user's own profile is theirs
  esac
  echo "$2 (DDS profile $without_shm)" >>"$out_dir/$1.log"
  USV_DDS_PROFILE=$without_shm launch "$1"
}

start() {  # start LABEL BINARY ARGS...
  local label=$1; shift
  command_of[$label]=$(printf '%q ' "$@")
  restarts[$label]=0
  names+=("$label")
  : >"$out_dir/$label.log"
  launch "$label"
}

alive_labels() {  # the labels of the processes not yet reaped, into the array `alive`
  alive=()
  local label
  for label in "${names[@]}"; do [[ -n "${exit_of[$label]:-}" ]] || alive+=("$label"); done
}

fault() {  # fault LABEL EXIT_CODE ACTION: what run.sh saw, for result.json's "faults"
  # The wall time, not a tick: the verdict finds the tick in run.db (recv_wall_ns), which
  # reading run.db now would get late on a loaded machine while the world runs on.
  printf '%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$EPOCHREALTIME" "$((SECONDS - run_started))" "$3" >>"$faults_file"
}

# wait_next [TIMER_PID]: waits, without polling, until a watched process or the timer ends.
# Sets `ended` to the label (or "timer"), `ended_status`; `ended` is empty after a signal.
wait_next() {
  local pids=() label done_pid="" status=0 pid
  alive_labels
  for label in "${alive[@]}"; do pids+=("${pid_of[$label]}"); done
  [[ -z "${1:-}" ]] || pids+=("$1")
  ended=""
  ended_status=0
  ((${#pids[@]})) || return 0
  # bash 5.2's `wait -n PID...` never returns for a child that ended while the shell ran a
  # foreground command (it is no longer a job); plain `wait PID` still has its status.
  for pid in "${pids[@]}"; do
    if ! kill -0 "$pid" 2>/dev/null; then
      wait "$pid" 2>/dev/null || status=$?
      done_pid=$pid
      break
    fi
  done
  [[ -n "${done_pid:-}" ]] || wait -n -p done_pid "${pids[@]}" 2>/dev/null || status=$?
  [[ -n "${done_pid:-}" ]] || return 0
  if [[ "${done_pid:-}" == "${1:-}" ]]; then ended=timer; return 0; fi
  ended=${label_of[$done_pid]}
  ended_status=$status
  exit_of[$ended]=$status
}

signal_all() {  # signal_all TERM|KILL: every process still running (TERM: once each)
  local label
  alive_labels
  for label in "${alive[@]}"; do
    [[ $1 == KILL || -z "${stopped_by[$label]:-}" ]] || continue
    kill "-$1" "${pid_of[$label]}" 2>/dev/null || true
    stopped_by[$label]=$1
  done
}

# reap_within SECONDS [services]: reaps what ends within SECONDS, for all processes together;
# without "services", it stops waiting when only services (a discovery server) are left:
# they never end on their own, stop_all ends them.
reap_within() {
  local timer
  sleep "$1" & timer=$!
  while :; do
    alive_labels
    local waiting_for=0 label
    for label in "${alive[@]}"; do
      [[ "${2:-}" == services || -z "${service_labels[$label]:-}" ]] && waiting_for=$((waiting_for + 1))
    done
    ((waiting_for)) || break
    wait_next "$timer"
    [[ "$ended" != timer ]] || { timer=""; break; }
  done
  stop_timer "$timer"
}

stop_all() {  # SIGTERM to all, one grace period for all together, then SIGKILL
  local label
  signal_all TERM
  reap_within 5 services
  alive_labels
  if ((${#alive[@]})); then
    echo "run.sh: ${alive[*]} did not stop within 5 s of SIGTERM; killing" >&2
    for label in "${alive[@]}"; do fault "$label" 137 "killed: did not stop within 5 s of SIGTERM"; done
    signal_all KILL
    reap_within 5 services
  fi
}

interrupted=0
trap 'interrupted=1' INT TERM

: >"$out_dir/pids.txt"
echo "run: scenario $scenario, vessels [$vessel_ids], domain $domain, folder $out_dir"
if ((${#is_external[@]})); then
  echo "run: no agent for vessel(s) ${external//,/ }: a bridge must answer for them on domain $domain"
fi
if [[ "$discovery" == auto ]]; then
  # A server on the host's own loopback could clash with another run's, and a bridge joining
  # from outside would have to know of it: only an isolated run chooses it by itself.
  fleet_size=$(wc -w <<<"$vessel_ids")
  if ((host_network == 0)) && [[ -z "${USV_DDS_PROFILE:-}" ]] && ((fleet_size >= discovery_server_from_vessels)); then
    discovery=server
  else
    discovery=simple
  fi
fi
if [[ "$discovery" == server ]]; then
  command -v fast-discovery-server >/dev/null || bad_input "--discovery server needs fast-discovery-server (Debian fastdds-tools)"
  export USV_DDS_PROFILE=$deploy_dir/profiles/discovery_server.xml
  # Clients that start before it is up keep calling it until it answers: no wait needed.
  start discovery fast-discovery-server -x "usv.discovery_server@$USV_DDS_PROFILE"
  service_labels[discovery]=1
  echo "run: discovery through a server on 127.0.0.1:11811 ($USV_DDS_PROFILE)"
fi
if ((view)) && [[ -z "${USV_VIEWER_OUTSIDE:-}" ]]; then
  start_viewer
fi
if ((record)); then
  # First, so that it hears every topic from the first sample on. Not niced: under load a
  # niced recorder matched the world's fleet state late and lost the first ticks
  # (docs/performance.md, "2026-12-24, seventh").
  start recorder "$bin_dir/usv_recorder" --scenario "$scenario" --out "$out_dir"
  sleep 0.05
fi
agents_started=0
for id in $vessel_ids; do [[ -n "${is_external[$id]:-}" ]] || agents_started=$((agents_started + 1)); done
# The world's first tick, and the coordinator's first assignment, wait for the readers run.sh
# starts (agents, coordinators, the recorder) and those it is told of: one that matched later
# would find only the writers' last 128 samples.
start world "$bin_dir/usv_world" --scenario "$scenario" --out "$out_dir" --progress-interval "$progress_interval" \
  --expect-readers "$((agents_started + 1 + record + standby_coordinator + extra_readers))"
# A small stagger: many participants created at the same instant contend for SHM locks.
sleep 0.05
expect_recorder=()
((record)) && expect_recorder=(--expect-recorder)
start coordinator "$bin_dir/usv_coordinator" --scenario "$scenario" --out "$out_dir" \
  --expect-agents "$agents_started" "${expect_recorder[@]}"
if ((standby_coordinator)); then
  # With the run: a standby must compute every tick from tick 0 on to be in step.
  sleep 0.05
  start standby_coordinator "$bin_dir/usv_coordinator" --scenario "$scenario" --out "$out_dir" --standby
fi
for id in $vessel_ids; do
  [[ -z "${is_external[$id]:-}" ]] || continue
  sleep 0.05
  start "agent_$id" "$bin_dir/usv_agent" --scenario "$scenario" --id "$id" "${expect_recorder[@]}"
done
find_host_pids

tail -n +1 -F "$out_dir/world.log" --pid="${pid_of[world]}" 2>/dev/null | sed -u 's/^/  /' &
tail_pid=$!

readonly max_coordinator_restarts=3
standby_running() { ((standby_coordinator)) && [[ -z "${exit_of[standby_coordinator]:-}" ]]; }
world_has_result() { [[ -f "$out_dir/result.json" ]]; }  # removed at the start: this run's
sleep "$wall_timeout" & timer_pid=$!
ended_by=""
while [[ -z "$ended_by" ]]; do
  wait_next "$timer_pid"
  if ((interrupted)); then ended_by=interrupted; break; fi
  case "$ended" in
    "") ;;  # a signal we do not act on woke the wait
    timer) timer_pid=""; ended_by=wall-clock-timeout ;;
    world)
      if [[ -f "$out_dir/result.json" ]] && ((ended_status == 0 || ended_status == 3)); then
        ended_by=finished
      else
        signal_all TERM  # first: the others must not run on without the world
        echo "run.sh: usv_world ended during the run ($ended_status); stopping every process" >&2
        fault world "$ended_status" "run stopped"
        ended_by=world-gone
      fi ;;
    coordinator)
      ended_early[coordinator]=1
      if ((ended_status == 0 || ended_status == 3)) || world_has_result; then
        # 0: it saw the run finish before the world exited; 3: it saw the world vanish; after
        # the world's result a crash changes nothing of the run (the verdict still counts it).
        ((ended_status == 0)) || fault coordinator "$ended_status" "none: the run had ended or the world vanished"
      elif standby_running; then
        # The standby takes over (docs/deploy.md, "Hot-standby coordinator"); the verdict
        # reads its standby.json.
        echo "run.sh: usv_coordinator ended ($ended_status); the standby coordinator takes over" >&2
        fault coordinator "$ended_status" "taken over by the standby"
      elif ((restarts[coordinator] < max_coordinator_restarts)); then
        restarts[coordinator]=$((restarts[coordinator] + 1))
        echo "run.sh: usv_coordinator ended ($ended_status); restarting it (${restarts[coordinator]} of $max_coordinator_restarts)" >&2
        fault coordinator "$ended_status" "restarted (${restarts[coordinator]} of $max_coordinator_restarts)"
        relaunch_without_shared_memory coordinator "run.sh: restart ${restarts[coordinator]} after $ended_status"
        find_host_pids
      else
        signal_all TERM
        echo "run.sh: usv_coordinator ended ($ended_status) after $max_coordinator_restarts restarts; stopping the run" >&2
        fault coordinator "$ended_status" "run stopped: no restart left"
        ended_by=coordinator-gone
      fi ;;
    discovery)
      ended_early[discovery]=1
      # Processes already matched keep talking directly; none can join any more.
      fault discovery "$ended_status" "none: the discovery server is gone, no process can join from now on"
      echo "run.sh: the discovery server ended during the run ($ended_status)" >&2 ;;
    standby_coordinator)
      ended_early[standby_coordinator]=1
      if ((ended_status != 0 && ended_status != 3)) && ! world_has_result; then
        # Not restarted: a standby started mid-run would not be in step (docs/deploy.md).
        echo "run.sh: the standby usv_coordinator ended during the run ($ended_status); not restarted" >&2
        fault standby_coordinator "$ended_status" "none: not restarted"
      fi ;;
    recorder)
      ended_early[recorder]=1
      # Exit 0: it recorded the run's final status (it may go before the world does). After
      # the world's result, a non-zero exit is lost data for the verdict, not a reason to stop.
      if ((ended_status != 0)) && ! world_has_result; then
        signal_all TERM  # first: every tick played from now on would be unrecorded
        echo "run.sh: usv_recorder ended during the run ($ended_status): its log is incomplete; stopping the run" >&2
        fault recorder "$ended_status" "run stopped: data lost"
        ended_by=recorder-gone
      elif ((ended_status != 0)); then
        fault recorder "$ended_status" "none: after the world's result (data lost)"
      fi ;;
    *)
      ended_early[$ended]=1
      if ((ended_status != 0)); then
        fault "$ended" "$ended_status" "none: the world decides whether its vessel is lost"
        echo "run.sh: $ended ended during the run ($ended_status)" >&2
      fi ;;
  esac
done
stop_timer "$timer_pid"; timer_pid=""

case "$ended_by" in
  finished)
    # The world has written its result; the others see RunStatus.finished and exit on their
    # own, all within one grace period.
    reap_within 10
    stop_all ;;
  world-gone|recorder-gone|coordinator-gone)
    stop_all ;;
  interrupted|wall-clock-timeout)
    echo "run.sh: ${ended_by//-/ }; stopping the run" >&2
    # The world writes its result when told to stop; the others then end on their own.
    if [[ -z "${exit_of[world]:-}" ]]; then kill -TERM "${pid_of[world]}" 2>/dev/null || true; stopped_by[world]=TERM; fi
    reap_within 10
    stop_all ;;
esac
kill "$tail_pid" 2>/dev/null || true
wait "$tail_pid" 2>/dev/null || true
tail_pid=""

# Without isolation, SHM segments of a killed process would stay in /dev/shm.
if ((host_network)) && command -v fastdds >/dev/null; then fastdds shm clean >/dev/null 2>&1 || true; fi

for label in "${names[@]}"; do
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$label" "${host_pid[$label]:-}" "${pid_of[$label]}" "${exit_of[$label]}" \
    "${stopped_by[$label]:--}" "${ended_early[$label]:-0}" "${restarts[$label]}"
done >"$processes_file"
verdict=$(python3 "$verdict_py" verdict --out "$out_dir" --processes "$processes_file" --faults "$faults_file" \
  --ended-by "$ended_by" --record "$record" --wall-timeout "$wall_timeout" --external "$external") || {
  echo "run.sh: could not judge the run (run_verdict.py failed)" >&2; exit "$EXIT_ERROR"; }
read -r exit_code outcome <<<"$verdict"  # run_verdict.py prints "EXIT_CODE OUTCOME"
echo "run: ${ended_by//-/ }; outcome $outcome; exit code $exit_code; result $out_dir/result.json"

if [[ -n "${viewer_pid:-}" ]]; then
  ((interrupted == 0)) || viewer_stop_requested=1
  linger_viewer "$viewer_pid"
  add_viewer_to_processes "${host_pid[viewer]:-}"
fi
exit "$exit_code"
}
