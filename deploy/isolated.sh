#!/usr/bin/env bash
# isolated.sh CMD [ARGS...]
#
# Runs CMD in a private network namespace that has only the loopback interface (up,
# multicast on, 224.0.0.0/4 routed to it) and a private mount namespace with its own
# tmpfs on /dev/shm. DDS traffic of CMD and of everything it starts therefore cannot
# leave the host, Fast DDS shared-memory segments of parallel runs cannot collide, and
# nothing is left in the host's /dev/shm afterwards. Every process started by CMD shares
# the namespace, so a launcher and all its children talk to each other normally.
#
# Exit status: CMD's own status; 125 when the namespace could not be set up.
set -euo pipefail

readonly self_name="isolated.sh"
readonly setup_failed=125

usage() {
  cat <<USAGE
usage: $self_name [--] CMD [ARGS...]

Runs CMD with loopback-only networking and a private /dev/shm (network and mount
namespaces). Propagates CMD's exit status; exits $setup_failed if the isolation cannot
be set up. Needs root, or unprivileged user namespaces.
USAGE
}

die() {
  echo "$self_name: $*" >&2
  exit "$setup_failed"
}

# Second stage, already inside the new namespaces (see the unshare call at the bottom).
inner_setup() {
  # Check first: if this stage was somehow started outside a fresh namespace, refuse
  # before touching any mount or route of the host.
  local interfaces
  interfaces=$(ip -o link show | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }')
  if [[ "$interfaces" != "lo" ]]; then
    die "refusing to run: interfaces other than lo exist here: $(echo "$interfaces" | tr '\n' ' ')"
  fi
  ip link set lo up || die "cannot bring lo up"
  ip link set lo multicast on || die "cannot enable multicast on lo"
  ip route add 224.0.0.0/4 dev lo || die "cannot route 224.0.0.0/4 to lo"
  mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs /dev/shm || die "cannot mount a private tmpfs on /dev/shm"

  # Re-check after set-up: only lo may exist, and it must be up.
  interfaces=$(ip -o link show | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }')
  if [[ "$interfaces" != "lo" ]]; then
    die "refusing to run: interfaces other than lo appeared: $(echo "$interfaces" | tr '\n' ' ')"
  fi
  if ! ip -o link show lo | grep -q 'UP'; then
    die "refusing to run: lo is not up"
  fi

  exec "$@"
}

if [[ $# -ge 1 && "$1" == "--isolated-inner-stage" ]]; then
  shift
  inner_setup "$@"
fi

if [[ $# -eq 0 ]]; then
  usage >&2
  exit 2
fi
case "$1" in
  -h|--help) usage; exit 0 ;;
  --) shift; [[ $# -ge 1 ]] || { usage >&2; exit 2; } ;;
esac

command -v unshare >/dev/null || die "unshare (util-linux) not found"
command -v ip >/dev/null || die "ip (iproute2) not found"

unshare_flags=(--net --mount --propagation private)
if [[ $EUID -ne 0 ]]; then
  # Without root, an unprivileged user namespace can still own the new namespaces.
  unshare_flags=(--user --map-root-user "${unshare_flags[@]}")
fi

# Probe first so that a refusal is reported clearly rather than as CMD's failure.
if ! probe_error=$(unshare "${unshare_flags[@]}" true 2>&1); then
  die "cannot create private network/mount namespaces (unshare ${unshare_flags[*]}: ${probe_error}); run as root or enable unprivileged user namespaces"
fi

self_path=$(readlink -f "${BASH_SOURCE[0]}")
exec unshare "${unshare_flags[@]}" -- bash "$self_path" --isolated-inner-stage "$@"
