#!/usr/bin/env bash
# experiment.sh stopped with Ctrl-C (SIGINT) and continued with --resume ends with the same
# summary as an uninterrupted experiment; an existing --out is refused without --resume or
# --force; --resume with other arguments is refused; a duplicate YAML key is an error.
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 15'
experiment=$source_dir/deploy/experiment.sh
args=(--scenario "$scenario" --trials 2 --strategies paper --seed 3)

"$experiment" "${args[@]}" --out "$scratch/whole" >"$scratch/whole.out" 2>&1 ||
  fail "the uninterrupted experiment exited $?: $(tail -3 "$scratch/whole.out")"

"$experiment" "${args[@]}" --out "$scratch/resumed" >"$scratch/first.out" 2>&1 &
pid=$!
kill_at_exit "$pid"
until compgen -G "$scratch/resumed/done/*.json" >/dev/null; do
  kill -0 "$pid" 2>/dev/null || fail "the experiment ended before it was interrupted: $(tail -3 "$scratch/first.out")"
  sleep 0.2
done
kill -INT "$pid"
status=0
wait "$pid" || status=$?
[[ $status -eq 130 ]] || fail "the interrupted experiment exited $status, expected 130: $(tail -3 "$scratch/first.out")"
[[ ! -e "$scratch/resumed/summary.json" ]] || fail "an interrupted experiment wrote a summary"
done_before=$(ls "$scratch/resumed/done" | wc -l)

status=0
"$experiment" "${args[@]}" --out "$scratch/resumed" >"$scratch/refused.out" 2>&1 || status=$?
[[ $status -ne 0 ]] && grep -q -- "--resume" "$scratch/refused.out" || fail "an existing --out was not refused clearly"
status=0
"$experiment" --scenario "$scenario" --trials 3 --strategies paper --seed 3 --out "$scratch/resumed" --resume \
  >"$scratch/other.out" 2>&1 || status=$?
[[ $status -ne 0 ]] && grep -q "trials" "$scratch/other.out" || fail "--resume with other arguments was not refused"

"$experiment" "${args[@]}" --out "$scratch/resumed" --resume >"$scratch/resume.out" 2>&1 ||
  fail "the resumed experiment exited $?: $(tail -3 "$scratch/resume.out")"
grep -q "resuming: $done_before of 2 runs already done" "$scratch/resume.out" || fail "the resume did not skip the finished run"
python3 - "$scratch/whole" "$scratch/resumed" <<'PY' || fail "the resumed experiment's summary differs from the uninterrupted one"
import csv, json, sys
a, b = sys.argv[1:]
sa, sb = (json.load(open(f"{d}/summary.json"))["strategies"] for d in (a, b))
if sa != sb:
    sys.exit(f"summary.json: {sa} != {sb}")
drop = ("wall_time_s", "run_dir")
ra, rb = ([{k: v for k, v in r.items() if k not in drop} for r in csv.DictReader(open(f"{d}/trials.csv"))] for d in (a, b))
if ra != rb:
    sys.exit(f"trials.csv: {ra} != {rb}")
PY

dup=$scratch/duplicate.yaml
{ cat "$scenario"; echo "seed: 99"; } >"$dup"
grep -c "^seed:" "$dup" | grep -q 2 || fail "the test scenario should hold seed twice"
status=0
"$experiment" --scenario "$dup" --trials 1 --strategies paper --out "$scratch/dup" >"$scratch/dup.out" 2>&1 || status=$?
[[ $status -ne 0 ]] && grep -q "seed" "$scratch/dup.out" && grep -qi "duplicate" "$scratch/dup.out" ||
  fail "a duplicate key was not refused with its name: $(cat "$scratch/dup.out")"
pass "experiment interrupted after $done_before run(s), resumed: same summary; --out and duplicate keys guarded"
