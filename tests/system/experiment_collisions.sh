#!/usr/bin/env bash
# experiment.sh's collision columns, with a stand-in launcher (USV_EXPERIMENT_RUN_SH) that
# writes the result.json run.sh would, without DDS: collisions split by kind in trials.csv,
# summary.json and summary.md, and only the USVs' own (vessel-obstacle, vessel-vessel,
# vessel-target) counted against the strategy; a target aground is not its collision.
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 15'
launcher=$scratch/fake_run.sh
# paper-0: the target ran aground, nothing else. paper-1: two USVs touched (two events) and
# one hit an island. apf-0: a USV rammed the target. apf-1: a result.json of before the
# split (collision_events only): the kinds are taken from the events. apf-2: both USVs
# collided (outcome all_collided): a valid trial the strategy lost, not an invalid one.
cat >"$launcher" <<'FAKE'
#!/usr/bin/env bash
set -euo pipefail
out=$3
mkdir -p "$out"
ok='"valid": true, "exit_code": 0, "invalid_reasons": [], "outcome": "captured", "capture_time_s": 40.0'
event() { echo "{\"sim_time_s\": 10.0, \"kind\": \"$1\", \"vessel_id\": $2, \"other\": \"x\"}"; }
case $(basename "$out") in
  paper-0) echo "{$ok, \"collisions\": 1, \"strategy_collisions\": 0, \"collisions_by_kind\": {\"vessel-obstacle\": 0, \"vessel-vessel\": 0, \"vessel-target\": 0, \"target-obstacle\": 1}, \"collision_events\": [$(event target-obstacle 0)]}" ;;
  paper-1) echo "{$ok, \"collisions\": 3, \"strategy_collisions\": 3, \"collisions_by_kind\": {\"vessel-obstacle\": 1, \"vessel-vessel\": 2, \"vessel-target\": 0, \"target-obstacle\": 0}, \"collision_events\": [$(event vessel-vessel 1), $(event vessel-vessel 2), $(event vessel-obstacle 3)]}" ;;
  apf-0) echo "{$ok, \"collisions\": 1, \"strategy_collisions\": 1, \"collisions_by_kind\": {\"vessel-obstacle\": 0, \"vessel-vessel\": 0, \"vessel-target\": 1, \"target-obstacle\": 0}, \"collision_events\": [$(event vessel-target 2)]}" ;;
  apf-1) echo "{$ok, \"collisions\": 2, \"collision_events\": [$(event target-obstacle 0), $(event vessel-obstacle 1)]}" ;;
  paper-2) echo "{$ok, \"collisions\": 0, \"collision_events\": []}" ;;
  apf-2) echo "{\"valid\": true, \"exit_code\": 0, \"invalid_reasons\": [], \"outcome\": \"all_collided\", \"collisions\": 2, \"collision_events\": [$(event vessel-vessel 1), $(event vessel-vessel 2)]}" ;;
esac >"$out/result.json"
FAKE
chmod +x "$launcher"
out=$scratch/experiment
USV_EXPERIMENT_RUN_SH=$launcher "$source_dir/deploy/experiment.sh" --scenario "$scenario" --trials 3 \
  --strategies paper,apf --out "$out" --seed 1 >"$scratch/experiment.out" 2>"$scratch/experiment.err" ||
  fail "experiment.sh exited $?: $(tail -3 "$scratch/experiment.err")"
summary=$out/summary.json
expect_json "$summary" 'r["strategies"]["paper"]["collisions"]' 4
expect_json "$summary" 'r["strategies"]["paper"]["strategy_collisions"]' 3
expect_json "$summary" 'r["strategies"]["paper"]["collisions_by_kind"]' \
  "{'vessel-obstacle': 1, 'vessel-vessel': 2, 'vessel-target': 0, 'target-obstacle': 1}"
expect_json "$summary" 'r["strategies"]["apf"]["collisions"]' 5
expect_json "$summary" 'r["strategies"]["apf"]["strategy_collisions"]' 4
expect_json "$summary" 'r["strategies"]["apf"]["collisions_by_kind"]' \
  "{'vessel-obstacle': 1, 'vessel-vessel': 2, 'vessel-target': 1, 'target-obstacle': 1}"
expect_json "$summary" '[r["strategies"]["apf"][k] for k in ("invalid", "captured", "all_collided")]' '[0, 2, 1]'
expect_json "$summary" 'r["strategies"]["paper"]["all_collided"]' 0
python3 - "$out/trials.csv" <<'PY' || fail "trials.csv lacks the collision columns or has them wrong"
import csv, sys
rows = {(r["strategy"], r["trial"]): r for r in csv.DictReader(open(sys.argv[1]))}
def cols(r):
    return [int(r[k]) for k in ("collisions", "strategy_collisions", "collisions_vessel_obstacle",
                                "collisions_vessel_vessel", "collisions_vessel_target", "collisions_target_obstacle")]
assert cols(rows["paper", "0"]) == [1, 0, 0, 0, 0, 1], rows["paper", "0"]
assert cols(rows["paper", "1"]) == [3, 3, 1, 2, 0, 0], rows["paper", "1"]
assert cols(rows["apf", "0"]) == [1, 1, 0, 0, 1, 0], rows["apf", "0"]
assert cols(rows["apf", "1"]) == [2, 1, 1, 0, 0, 1], rows["apf", "1"]
PY
grep -q "strategy collisions | collisions V-O / V-V / V-T / T-O |" "$out/summary.md" ||
  fail "summary.md lacks the collision columns: $(grep '| strategy' "$out/summary.md")"
grep -q "| 3 | 1 / 2 / 0 / 1 |" <(grep '^| paper ' "$out/summary.md") ||
  fail "summary.md paper row: $(grep '^| paper ' "$out/summary.md")"
grep -q "| 1 | 4 | 1 / 2 / 1 / 1 |" <(grep '^| apf ' "$out/summary.md") ||
  fail "summary.md apf row: $(grep '^| apf ' "$out/summary.md")"
pass "collisions by kind in trials.csv, summary.json and summary.md; the target aground is not the strategy's"
