#!/usr/bin/env bash
# A reader killed with SIGKILL while it starts, replaced at once: the replacement, on
# deploy/profiles/localhost_udp.xml (what run.sh gives a restarted coordinator), receives
# from a writer on the default localhost.xml. Why not localhost.xml: a replacement that
# takes the shared-memory port of a participant its peers have not dropped yet receives
# nothing from them (Fast DDS 2.9.1; docs/topics.md, "Coming back after a crash"); how
# often depends on timing (7 of 8 rounds in one reproduction, none in another), so this
# test checks the remedy, not the fault.
# Run inside deploy/isolated.sh:  replaced_reader_test.sh USV_TOPIC SAMPLE_WRITER PROFILES_DIR
set -uo pipefail
usv_topic=$1
writer=$2
profiles=$3
rounds=8
failures=0
"$writer" --dds-profile "$profiles/localhost.xml" usv/vessel_state 3 --hold >/dev/null 2>&1 &
writer_pid=$!
"$usv_topic" --dds-profile "$profiles/localhost.xml" echo usv/vessel_state --count 3 --timeout 30 >/dev/null ||
  { echo "FAIL the first reader got no sample"; kill "$writer_pid"; exit 1; }
for round in $(seq "$rounds"); do
  # The reader to kill dies while it starts (holding its shared-memory port half set up):
  # what left the next localhost.xml readers deaf from about the sixth round on.
  "$usv_topic" --dds-profile "$profiles/localhost.xml" echo usv/vessel_state --timeout 60 >/dev/null 2>&1 &
  victim=$!
  sleep 0.7
  kill -KILL "$victim"; wait "$victim" 2>/dev/null
  if ! "$usv_topic" --dds-profile "$profiles/${REPLACEMENT_PROFILE:-localhost_udp.xml}" echo usv/vessel_state \
      --count 3 --timeout 20 >/dev/null 2>&1; then
    echo "FAIL round $round: the replacement reader received nothing in 20 s"
    failures=$((failures + 1))
  fi
done
kill "$writer_pid"; wait "$writer_pid" 2>/dev/null
((failures == 0)) && echo "replaced reader: $rounds of $rounds replacements received"
exit $((failures > 0))
