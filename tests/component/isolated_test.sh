#!/usr/bin/env bash
# Checks deploy/isolated.sh: loopback only, private /dev/shm, exit status, no leftovers,
# signal forwarding, refusal outside a fresh namespace. Runs on the host (it only starts
# isolated.sh itself, no DDS program).
set -uo pipefail
isolated=${1:?usage: isolated_test.sh PATH/TO/isolated.sh}
failures=0
check() {  # check DESCRIPTION COMMAND...
  local description=$1
  shift
  if "$@"; then echo "ok   $description"; else echo "FAIL $description"; failures=$((failures + 1)); fi
}

only_loopback() { [[ "$("$isolated" ip -o link show | awk -F': ' '{print $2}')" == "lo" ]]; }
loopback_up_with_multicast() {
  # Capture first: with pipefail, grep -q closing the pipe early would fail the pipeline.
  local link routes
  link=$("$isolated" ip -o link show lo) && routes=$("$isolated" ip route show table all) || return 1
  [[ "$link" == *MULTICAST* && "$link" == *UP* && "$routes" == *"224.0.0.0/4 dev lo"* ]]
}
private_shm() {
  local marker="isolated-test-$$"
  "$isolated" bash -c "touch /dev/shm/$marker && [[ \$(ls /dev/shm) == $marker ]]" && [[ ! -e /dev/shm/$marker ]]
}
exit_status() { "$isolated" bash -c 'exit 7'; [[ $? -eq 7 ]]; }
signal_status() { "$isolated" bash -c 'kill -KILL $$' 2>/dev/null; [[ $? -eq 137 ]]; }
no_leftovers() {
  local tag="isolated-leftover-$$"
  "$isolated" bash -c "exec -a $tag sleep 300 & exit 0"
  sleep 0.5
  ! pgrep -f "$tag" >/dev/null
}
term_is_forwarded() {
  "$isolated" bash -c 'trap "exit 42" TERM; sleep 60 & wait' &
  local runner=$!
  sleep 1
  kill -TERM "$runner"
  wait "$runner"
  [[ $? -eq 42 ]]
}
inner_stage_refuses_on_host() {
  "$isolated" --isolated-inner-stage true 2>/dev/null
  [[ $? -eq 125 ]]
}
usage_without_command() { "$isolated" >/dev/null 2>&1; [[ $? -eq 2 ]]; }

check "only lo exists inside" only_loopback
check "lo is up with multicast and 224.0.0.0/4 routed to it" loopback_up_with_multicast
check "/dev/shm is private and empty, nothing left on the host" private_shm
check "exit status of CMD is propagated" exit_status
check "death by signal is reported as 128+N" signal_status
check "processes CMD leaves behind are killed" no_leftovers
check "SIGTERM is forwarded to CMD" term_is_forwarded
check "the inner stage refuses to run outside a fresh namespace" inner_stage_refuses_on_host
check "no command: usage and status 2" usage_without_command
exit $((failures > 0))
