#!/usr/bin/env bash
# A stranger on the domain: while agent 2 plays vessel 2, a second writer (usv_bridge_probe
# --stray-at) sends one full-ahead command for vessel 2 and exits. The world must refuse it
# (the vessel's commands come from its own writer), name the writer in result.json, keep
# vessel 2 in the hunt, and the run must be byte-identical to an undisturbed one.
source "$(dirname "$0")/lib.sh"

scenario=$scratch/short.yaml
# Long enough (in wall time) for the stray writer to join before the run ends.
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 50; s["simulation"]["step_s"] = 0.02'
stray_tick=100

"$run_sh" "$scenario" --out "$scratch/reference" --domain 71 --timeout 300 >"$scratch/reference.out" 2>&1 ||
  fail "reference run failed: $(tail -5 "$scratch/reference.out")"

run_dir=$scratch/run
"$run_sh" "$scenario" --out "$run_dir" --domain 72 --timeout 300 >"$scratch/run.out" 2>&1 &
launcher=$!
kill_at_exit "$launcher"
stray_status=0
timeout -k 5 200 "$bin_dir/usv_bridge_probe" --id 2 --scenario "$scenario" --domain 72 --stray-at "$stray_tick" \
  >"$scratch/stray.jsonl" 2>"$scratch/stray.err" || stray_status=$?
((stray_status == 0)) || fail "the stray writer exited $stray_status: $(tail -3 "$scratch/stray.err")"
grep -q '"kind":"stray","written":true' "$scratch/stray.jsonl" || fail "the stray command was not written"
launcher_status=0
wait "$launcher" || launcher_status=$?
((launcher_status == 0)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"

result=$run_dir/result.json
expect_json "$result" 'len(r["lost_vessels"])' 0
expect_json "$result" '[v["status"] for v in r["vessels"] if v["id"] == 2]' "['active']"
expect_json "$result" '[f["vessel_id"] for f in r["foreign_commands"]]' "[2]"
expect_json "$result" 'r["foreign_commands"][0]["count"] >= 1 and len(r["foreign_commands"][0]["writer"]) > 20' True
cmp -s "$scratch/reference/trajectory.csv" "$run_dir/trajectory.csv" ||
  fail "the trajectory differs from the undisturbed run (the stray command was applied?)"
pass "a stray command for vessel 2 at tick $stray_tick was refused ($(json "$result" 'r["foreign_commands"][0]["writer"]')), vessel 2 stayed, trajectory identical over $(json "$result" 'r["ticks"]') ticks"
