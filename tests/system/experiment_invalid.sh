#!/usr/bin/env bash
# experiment.sh with a stand-in launcher (USV_EXPERIMENT_RUN_SH) whose runs are invalid on
# purpose: an invalid run is played again up to twice, the invalid attempts are kept, and a
# trial still invalid counts in the "invalid" column only, never as an escape or a failure
# of its strategy. No DDS: the stand-in writes the result.json run.sh would.
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 15'
launcher=$scratch/fake_run.sh
# Trial 0: invalid every time (exit 4). Trial 1: invalid once (exit 6), then captured.
cat >"$launcher" <<'FAKE'
#!/usr/bin/env bash
set -euo pipefail
out=$3
mkdir -p "$out"
trial=$(basename "$out"); trial=${trial##*-}
count_file=$(dirname "$out")/attempts-$trial
echo x >>"$count_file"
attempt=$(wc -l <"$count_file")
if [[ $trial == 0 ]] || { [[ $trial == 1 ]] && ((attempt == 1)); }; then
  code=$((trial == 0 ? 4 : 6))
  echo "{\"outcome\": \"escaped\", \"valid\": false, \"exit_code\": $code, \"invalid_reasons\": [\"stand-in reason $attempt\"]}" >"$out/result.json"
  exit "$code"
fi
echo '{"outcome": "captured", "capture_time_s": 42.5, "valid": true, "exit_code": 0, "invalid_reasons": []}' >"$out/result.json"
FAKE
chmod +x "$launcher"
out=$scratch/experiment
USV_EXPERIMENT_RUN_SH=$launcher "$source_dir/deploy/experiment.sh" --scenario "$scenario" --trials 2 --strategies paper \
  --out "$out" --seed 1 >"$scratch/experiment.out" 2>"$scratch/experiment.err" ||
  fail "experiment.sh exited $?: $(tail -3 "$scratch/experiment.err")"
summary=$out/summary.json
expect_json "$summary" 'r["strategies"]["paper"]["trials"]' 2
expect_json "$summary" 'r["strategies"]["paper"]["invalid"]' 1
expect_json "$summary" 'r["strategies"]["paper"]["valid_trials"]' 1
expect_json "$summary" 'r["strategies"]["paper"]["reruns"]' 3
expect_json "$summary" 'r["strategies"]["paper"]["captured"]' 1
expect_json "$summary" 'r["strategies"]["paper"]["capture_rate"]' 1.0
expect_json "$summary" 'r["strategies"]["paper"]["escapes"]' 0
python3 - "$out/trials.csv" <<'PY' || fail "trials.csv does not mark the invalid trial"
import csv, sys
rows = {r["trial"]: r for r in csv.DictReader(open(sys.argv[1]))}
bad, good = rows["0"], rows["1"]
assert bad["valid"] == "False" and bad["attempts"] == "3" and bad["exit_code"] == "4", bad
assert bad["invalid_reasons"] == "stand-in reason 3", bad
assert good["valid"] == "True" and good["attempts"] == "2" and good["outcome"] == "captured", good
PY
for kept in paper-0.invalid-1 paper-0.invalid-2 paper-1.invalid-1; do
  [[ -f "$out/trials/$kept/result.json" ]] || fail "the invalid attempt $kept was not kept"
done
[[ ! -e "$out/trials/paper-1.invalid-2" ]] || fail "a valid run was played again"
grep -q "| paper | 2 | 1 | 1 | 100% |" "$out/summary.md" || fail "summary.md lacks the invalid column: $(grep paper "$out/summary.md")"
pass "invalid runs played again (3 reruns), one invalid trial in its own column, not counted as an escape"
