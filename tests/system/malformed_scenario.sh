#!/usr/bin/env bash
# A malformed scenario is refused before any process starts, with a message naming the
# file and the key; so is an unknown key.
source "$(dirname "$0")/lib.sh"

check_refused() {  # check_refused EDIT EXPECTED_TEXT...
  local edit=$1; shift
  local scenario=$scratch/bad.yaml out status=0
  scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" "$edit"
  out=$("$run_sh" "$scenario" --out "$scratch/bad-run" 2>&1) || status=$?
  [[ $status -eq 2 ]] || fail "run.sh exited $status for a bad scenario ($edit); output: $out"
  for text in "$scenario" "$@"; do
    grep -qF -- "$text" <<<"$out" || fail "message lacks '$text': $out"
  done
  [[ ! -e "$scratch/bad-run/world.log" ]] || fail "a process was started for a bad scenario"
}
check_refused 's["target"]["speed_mps"] = -3' "'target.speed_mps'" "allowed (0, 100]"
check_refused 's["simulation"]["step_secs"] = 0.1' "'simulation.step_secs'" "not a known setting"
check_refused 'del s["vessels"]' "'vessels'" "required"
check_refused 's["vessels"][1]["start"] = [0, 190]' "'vessels[1].start'" "north_island"
pass "malformed scenarios refused with the key named"
