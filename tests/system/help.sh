#!/usr/bin/env bash
# Every binary answers --help (exit 0, a usage line) and refuses an unknown flag (exit 2).
source "$(dirname "$0")/lib.sh"
count=0
for b in "$bin_dir"/*; do
  [[ -x "$b" && -f "$b" ]] || continue
  out=$("$b" --help 2>&1) || fail "$(basename "$b") --help exited $?"
  grep -qi "usage" <<<"$out" || fail "$(basename "$b") --help prints no usage line"
  status=0
  "$b" --no-such-flag >/dev/null 2>&1 || status=$?
  [[ $status -eq 2 ]] || fail "$(basename "$b") --no-such-flag exited $status, expected 2"
  count=$((count + 1))
done
for s in run.sh setup.sh isolated.sh test.sh experiment.sh pki.sh boat_in_a_box.sh; do
  out=$("$source_dir/deploy/$s" --help 2>&1) || fail "deploy/$s --help exited $?"
  grep -qi "usage\|$s" <<<"$out" || fail "deploy/$s --help says nothing useful: $out"
done
((count >= 4)) || fail "only $count binaries found in $bin_dir"
pass "$count binaries answer --help"
