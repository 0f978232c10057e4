#!/usr/bin/env bash
# 21 reader processes and then one writer process (the highest participant id) on the
# localhost profile: every reader must find the writer. With Fast DDS's default
# maxInitialPeersRange (4) only 4 of 21 did. Run inside deploy/isolated.sh.
#   many_processes_test.sh USV_TOPIC SAMPLE_WRITER PROFILE_XML
set -uo pipefail
usv_topic=$1
writer=$2
profile=$3
readers=21
pids=()
for i in $(seq "$readers"); do
  "$usv_topic" --dds-profile "$profile" echo usv/run_status --count 1 --timeout 60 >/dev/null 2>&1 &
  pids+=($!)
  sleep 0.05  # a stagger avoids SHM start-up races (dds-notes)
done
"$writer" --dds-profile "$profile" usv/run_status 1 --hold &
writer_pid=$!
found=0
for pid in "${pids[@]}"; do wait "$pid" && found=$((found + 1)); done
kill -TERM "$writer_pid" 2>/dev/null
wait "$writer_pid" 2>/dev/null
echo "$found of $readers reader processes found the writer"
[[ $found -eq $readers ]]
