#!/usr/bin/env bash
# A fleet of 12 USVs: more instances than Fast DDS's default limit of 10 per keyed topic.
# Every agent waits for every vessel's state each tick, so a dropped 11th or 12th state
# would stall the run and get agents marked lost; here none may be.
source "$(dirname "$0")/lib.sh"

scenario=$scratch/twelve.yaml
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" '
s["simulation"]["time_limit_s"] = 20
s["vessels"] = [{"id": i + 1, "start": [-420 + 30 * (i % 6), -420 + 40 * (i // 6)], "heading_deg": 45} for i in range(12)]'
"$run_sh" "$scenario" --out "$scratch/run" --domain 41 >/dev/null || fail "run.sh exited $?"
result=$scratch/run/result.json
expect_json "$result" 'len(r["vessels"])' 12
expect_json "$result" 'len(r["lost_vessels"])' 0
expect_json "$result" 'all(v["status"] == "active" and v["path_length_m"] > 100 for v in r["vessels"])' True
expect_json "$result" 'r["ticks"]' 400
all_exited_zero "$scratch/run"
pass "12 vessels, every state delivered for $(json "$result" 'r["ticks"]') ticks"
