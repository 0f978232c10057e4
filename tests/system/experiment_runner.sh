#!/usr/bin/env bash
# The experiment runner plays seeded trials of each strategy as real runs and summarises
# them: one trial per strategy on a short escape scenario, then the files are checked.
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short_escape.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 30'
out=$scratch/experiment
"$source_dir/deploy/experiment.sh" --scenario "$scenario" --trials 2 --strategies paper,apf --out "$out" --seed 5 \
  >"$scratch/experiment.out" 2>"$scratch/experiment.err" || fail "experiment.sh exited $?: $(tail -3 "$scratch/experiment.err")"
grep -q "ETA" "$scratch/experiment.err" || fail "no progress bar with an ETA"
[[ $(($(wc -l <"$out/trials.csv") - 1)) -eq 4 ]] || fail "trials.csv should hold 4 runs"
expect_json "$out/summary.json" 'sorted(r["strategies"])' "['apf', 'paper']"
expect_json "$out/summary.json" 'all(s["trials"] == 2 for s in r["strategies"].values())' True
expect_json "$out/summary.json" 'all(s["invalid"] == 0 and s["valid_trials"] == 2 for s in r["strategies"].values())' True
expect_json "$out/summary.json" 'len({s["trials_all_captured"] for s in r["strategies"].values()})' 1
grep -q "| paper | 2 |" "$out/summary.md" || fail "summary.md lacks the paper row"
# Every run of every strategy kept the separation floor, and the least distance is reported.
for result in "$out"/trials/*/result.json; do
  [[ $result == *.invalid-* ]] || expect_separation_floor "$result" "$scenario" >/dev/null
done
grep -q "least_usv_usv_pair" "$out/trials.csv" || fail "trials.csv lacks the least-separation pair"
grep -q "Least USV-USV hull distance" "$out/summary.md" || fail "summary.md lacks the least separation"
# The same trial gives every strategy the same start positions.
python3 - "$out" <<'PY' || fail "strategies of one trial did not share their start positions"
import sys, yaml
a = yaml.safe_load(open(f"{sys.argv[1]}/scenarios/paper-1.yaml"))["vessels"]
b = yaml.safe_load(open(f"{sys.argv[1]}/scenarios/apf-1.yaml"))["vessels"]
sys.exit(0 if a == b else 1)
PY
# Bad arguments are refused with the flag named.
status=0
"$source_dir/deploy/experiment.sh" --scenario "$scenario" --trials 0 --out "$scratch/x" 2>"$scratch/bad.err" || status=$?
[[ $status -eq 2 ]] && grep -q -- "--trials" "$scratch/bad.err" || fail "--trials 0 was not refused clearly"
pass "experiment runner: 4 runs summarised"
