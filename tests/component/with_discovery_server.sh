#!/usr/bin/env bash
# with_discovery_server.sh PROFILE_XML CMD [ARGS...]
# Starts a Fast DDS discovery server from the "usv.discovery_server" profile of
# PROFILE_XML, runs CMD, then stops the server (SIGTERM, SIGKILL after 5 s). Meant to run
# inside deploy/isolated.sh. Exit status: CMD's.
set -euo pipefail
profile=$1
shift
# The server binary itself: the "fastdds discovery" front-end does not pass SIGTERM on.
fast-discovery-server -x "usv.discovery_server@${profile}" >/dev/null &
server=$!
stop_server() {
  kill -TERM "$server" 2>/dev/null || return 0
  for _ in $(seq 50); do kill -0 "$server" 2>/dev/null || return 0; sleep 0.1; done
  kill -KILL "$server" 2>/dev/null || true
}
trap stop_server EXIT
sleep 1  # let the server bind before the clients announce themselves
set +e
"$@"
status=$?
exit "$status"
