#!/usr/bin/env bash
# usv_topic echo against a real writer process; run inside deploy/isolated.sh.
#   topic_echo_test.sh USV_TOPIC SAMPLE_WRITER
set -uo pipefail
usv_topic=$1
writer=$2
out=/dev/shm/echo.jsonl   # private tmpfs of isolated.sh
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

"$usv_topic" echo usv/vessel_state --count 3 --timeout 30 > "$out" &
echo_pid=$!
"$writer" usv/vessel_state 3 || fail "sample_writer exited with $?"
wait "$echo_pid" || fail "usv_topic echo exited with $?"
[[ $(wc -l < "$out") -eq 3 ]] || fail "expected 3 JSON lines, got: $(cat "$out")"
for id in 1 2 3; do
  grep -q "^{\"vessel_id\":$id,\"sim_time_ns\":1500000000,\"tick\":15,\"x_m\":12.5,.*\"status\":\"VESSEL_ACTIVE\"}$" "$out" ||
    fail "no line for vessel $id in: $(cat "$out")"
done

# A late joiner gets transient-local samples (the writer runs first here).
"$writer" usv/hunt_status &
writer_pid=$!
sleep 1
"$usv_topic" echo usv/hunt_status --count 1 --timeout 30 > "$out" || fail "late echo exited with $?"
wait "$writer_pid" || fail "sample_writer (hunt_status) exited with $?"
grep -q '"strategy":"paper"' "$out" || fail "hunt_status line: $(cat "$out")"

# A command writer killed with SIGKILL is reported lost within about its 500 ms lease.
"$usv_topic" echo usv/vessel_command --liveliness --timeout 20 > "$out" &
echo_pid=$!
"$writer" usv/vessel_command 1 --hold &
agent=$!
# Kill only after a sample arrived: a writer is alive as soon as it matches, and one killed
# before its first sample has no key to lose.
for _ in $(seq 100); do
  grep -q '"liveliness":"alive"' "$out" && grep -q '^{"vessel_id":1,' "$out" && break
  sleep 0.1
done
grep -q '"liveliness":"alive"' "$out" || fail "command writer never reported alive: $(cat "$out")"
grep -q '^{"vessel_id":1,' "$out" || fail "no command sample echoed before the kill: $(cat "$out")"
kill -KILL "$agent"
killed_at=$(date +%s%N)
for _ in $(seq 100); do grep -q '"liveliness":"lost"' "$out" && break; sleep 0.05; done
lost_after_ms=$(( ($(date +%s%N) - killed_at) / 1000000 ))
grep -q '"liveliness":"lost","writer":"[0-9a-f]*","keys":\[1\]' "$out" ||
  fail "killed command writer not reported lost with its key: $(cat "$out")"
echo "killed command writer reported lost after ~${lost_after_ms} ms"
kill -TERM "$echo_pid"; wait "$echo_pid"

# Timeout without samples: status 1; unknown topic: status 2.
"$usv_topic" echo usv/run_status --count 1 --timeout 1 >/dev/null 2>&1
[[ $? -eq 1 ]] || fail "timeout did not exit 1"
"$usv_topic" echo usv/nope --timeout 1 >/dev/null 2>&1
[[ $? -eq 2 ]] || fail "unknown topic did not exit 2"

[[ $failures -eq 0 ]] && echo "usv_topic echo: all checks passed"
exit $((failures > 0))
