#!/usr/bin/env bash
# isolated.sh [--] CMD [ARGS...]
#
# Runs CMD in private namespaces so that its DDS traffic cannot leave the host and nothing
# it creates outlives it:
#   network  only the loopback interface, up, multicast on, 224.0.0.0/4 routed to it;
#   mount    a private tmpfs on /dev/shm: Fast DDS shared-memory segments of parallel runs
#            cannot collide and vanish with the run;
#   pid      every process CMD starts is killed when CMD exits (no stray server or agent
#            keeps running, invisible, in a forgotten namespace).
# All processes started by CMD share these namespaces and talk to each other normally.
# USV_HOST_PROC_FD names an open descriptor of the host's /proc, for host PIDs (run.sh's
# processes.json).
#
# Exit status: CMD's own (128+N if a signal N killed it); 125 when the namespaces could not
# be set up. SIGTERM, SIGINT or SIGHUP to isolated.sh is passed to CMD as SIGTERM; if
# isolated.sh itself is killed, everything inside is killed too.
set -euo pipefail

readonly self_name="isolated.sh"
readonly setup_failed=125

usage() {
  cat <<USAGE
usage: $self_name [--] CMD [ARGS...]

Runs CMD with loopback-only networking, a private /dev/shm and its own process namespace
(network, mount and pid namespaces). Processes CMD leaves behind are killed when it exits.
Propagates CMD's exit status; exits $setup_failed if the isolation cannot be set up.
Needs root, or unprivileged user namespaces.
USAGE
}

die() {
  echo "$self_name: $*" >&2
  exit "$setup_failed"
}

list_interfaces() {
  ip -o link show | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }'
}

# Stage 2: PID 1 of the new namespaces (see the unshare call at the bottom).
inner_stage() {
  # A stop request may come before CMD runs: remember it (PID 1 would ignore it otherwise).
  stop_requested=0
  trap 'stop_requested=1' TERM INT HUP
  # Check first: if this stage was somehow started outside fresh namespaces, refuse before
  # touching any mount or route of the host.
  local interfaces
  interfaces=$(list_interfaces)
  if [[ "$interfaces" != "lo" ]]; then
    die "refusing to run: interfaces other than lo exist here: $(echo "$interfaces" | tr '\n' ' ')"
  fi
  [[ $$ -eq 1 ]] || die "refusing to run: not the first process of a new pid namespace"

  ip link set lo up || die "cannot bring lo up"
  ip link set lo multicast on || die "cannot enable multicast on lo"
  ip route add 224.0.0.0/4 dev lo || die "cannot route 224.0.0.0/4 to lo"
  mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs /dev/shm || die "cannot mount a private tmpfs on /dev/shm"

  # Re-check after set-up: only lo may exist, and it must be up.
  interfaces=$(list_interfaces)
  if [[ "$interfaces" != "lo" ]]; then
    die "refusing to run: interfaces other than lo appeared: $(echo "$interfaces" | tr '\n' ' ')"
  fi
  ip -o link show lo | grep -q '[<,]UP[,>]' || die "refusing to run: lo is not up"

  # CMD runs as a child, not as PID 1: PID 1 ignores signals it has no handler for, which
  # would make CMD deaf to SIGTERM. This shell forwards them and reaps orphans.
  run_and_forward "$@"
}

# Runs "$@" in the background, passes the first SIGTERM/SIGINT/SIGHUP on to it as one
# SIGTERM (the outer stage may repeat its request), and exits with its status.
run_and_forward() {
  set +e
  "$@" 0<&0 &
  child=$!
  forwarded=0
  forward_once() {
    if [[ $forwarded -eq 0 ]]; then
      forwarded=1
      kill -TERM "$child" 2>/dev/null
    fi
  }
  trap forward_once TERM INT HUP
  [[ $stop_requested -eq 0 ]] || forward_once
  while kill -0 "$child" 2>/dev/null; do
    wait "$child"
  done
  wait "$child"
  exit $?
}

if [[ $# -ge 1 && "$1" == "--isolated-inner-stage" ]]; then
  shift
  inner_stage "$@"
fi

if [[ $# -eq 0 ]]; then
  usage >&2
  exit 2
fi
case "$1" in
  -h|--help) usage; exit 0 ;;
  --) shift; [[ $# -ge 1 ]] || { usage >&2; exit 2; } ;;
esac

for tool in unshare setpriv ip mount; do
  command -v "$tool" >/dev/null || die "$tool not found (util-linux / iproute2)"
done

unshare_flags=(--net --mount --propagation private --pid --fork --kill-child --mount-proc)
if [[ $EUID -ne 0 ]]; then
  # Without root, an unprivileged user namespace can still own the new namespaces.
  unshare_flags=(--user --map-root-user "${unshare_flags[@]}")
fi

# Probe first so that a refusal is reported clearly rather than as CMD's failure.
if ! probe_error=$(unshare "${unshare_flags[@]}" true 2>&1); then
  die "cannot create private namespaces (unshare ${unshare_flags[*]}: ${probe_error}); run as root or enable unprivileged user namespaces"
fi

self_path=$(readlink -f "${BASH_SOURCE[0]}")
# Inside, /proc shows the namespace's own PIDs. An open descriptor of this side's /proc lets
# CMD name its processes by their host PIDs: /proc/self/fd/$USV_HOST_PROC_FD/<pid>/status (NSpid
# maps one to the other). Nested under another isolated.sh, the outermost one's is kept.
if [[ -z "${USV_HOST_PROC_FD:-}" || ! -r /proc/self/fd/${USV_HOST_PROC_FD}/self/status ]]; then
  exec {host_proc_fd}</proc
  export USV_HOST_PROC_FD=$host_proc_fd
fi
# unshare 2.38 blocks SIGTERM/SIGINT in its parent process instead of forwarding them, so
# this shell stays in front and forwards them to the namespace's PID 1 (our inner stage).
# A request that arrives before that PID 1 has its handler would be ignored by it, so the
# request is repeated until the namespace is gone; the inner stage passes only the first on.
namespace_launcher=""
stop_pending=0
forward_to_namespace() {
  [[ -n "$namespace_launcher" ]] || return 0
  local inner
  inner=$(cat "/proc/$namespace_launcher/task/$namespace_launcher/children" 2>/dev/null) || true
  for pid in $inner; do kill -TERM "$pid" 2>/dev/null; done
}
request_stop() {
  stop_pending=1
  forward_to_namespace
}
trap request_stop TERM INT HUP

set +e
# --pdeathsig: if this shell is killed, unshare is killed, and --kill-child takes the
# namespace down with it.
setpriv --pdeathsig KILL unshare "${unshare_flags[@]}" -- bash "$self_path" --isolated-inner-stage "$@" 0<&0 &
namespace_launcher=$!

while kill -0 "$namespace_launcher" 2>/dev/null; do
  if [[ $stop_pending -eq 1 ]]; then
    sleep 0.2
    forward_to_namespace
  else
    wait "$namespace_launcher"
  fi
done
wait "$namespace_launcher"
exit $?
