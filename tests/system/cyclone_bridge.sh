#!/usr/bin/env bash
# Another vendor on the same topics (docs/cyclone.md): a lock-step hunt in which vessel 2 is
# played by usv_cyclone_bridge (C, Cyclone DDS, types from idl/usv.idl by idlc; run.sh
# --external 2 starts no agent for it), while usv_cyclone_reader (Cyclone too) subscribes to
# every topic. The hunt must be captured with vessel 2 active and every one of its ticks
# answered by the Cyclone bridge, and every sample the Cyclone reader received must equal the
# recorder's run.db bit for bit (compare_run_db.py), and the other way round.
source "$(dirname "$0")/lib.sh"

[[ -x "$bin_dir/usv_cyclone_bridge" && -x "$bin_dir/usv_cyclone_reader" ]] ||
  fail "usv_cyclone_bridge / usv_cyclone_reader not built (CycloneDDS missing? deploy/setup.sh installs it)"

# The default hunt without the rock on vessel 2's way north: the Cyclone bridge steers
# straight for its slot point and avoids nothing.
scenario=$scratch/default_open.yaml
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" \
  's["map"]["obstacles"] = [o for o in s["map"]["obstacles"] if o["name"] != "south_rock"]'
domain=57
run_dir=$scratch/run
samples=$scratch/cyclone_samples.jsonl

# The reader first: it says "ready" once subscribed (its stdout, read here without polling).
exec {reader_out}< <(exec "$bin_dir/usv_cyclone_reader" --out "$samples" --domain "$domain" --max-wall-s 240 \
  2>"$scratch/reader.err")
reader_pid=$!
kill_at_exit "$reader_pid"
read -r -t 60 -u "$reader_out" line || fail "usv_cyclone_reader did not start: $(tail -3 "$scratch/reader.err")"
[[ "$line" == ready ]] || fail "usv_cyclone_reader said '$line' instead of ready"

"$run_sh" "$scenario" --out "$run_dir" --domain "$domain" --external 2 --timeout 200 >"$scratch/run.out" 2>&1 &
launcher=$!
kill_at_exit "$launcher"
"$bin_dir/usv_cyclone_bridge" --id 2 --domain "$domain" --max-surge 15 --max-wall-s 220 \
  >"$scratch/bridge.out" 2>"$scratch/bridge.err" &
bridge=$!
kill_at_exit "$bridge"

launcher_status=0
wait "$launcher" || launcher_status=$?
((launcher_status == 0)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"
bridge_status=0
wait "$bridge" || bridge_status=$?
((bridge_status == 0)) || fail "usv_cyclone_bridge exited $bridge_status: $(tail -5 "$scratch/bridge.err")"
read -r -t 60 -u "$reader_out" reader_summary || fail "usv_cyclone_reader printed no summary: $(tail -3 "$scratch/reader.err")"
reader_status=0
wait "$reader_pid" || reader_status=$?
((reader_status == 0)) || fail "usv_cyclone_reader exited $reader_status: $(tail -3 "$scratch/reader.err")"
grep -q "no agent for vessel(s) 2" "$scratch/run.out" || fail "run.sh did not report vessel 2 as external"

# The run: captured, clean, vessel 2 in the hunt to the end.
result=$run_dir/result.json
all_exited_zero "$run_dir"
expect_json "$run_dir/processes.json" 'sorted(r.keys())' "['agent_1', 'agent_3', 'coordinator', 'recorder', 'world']"
expect_json "$result" 'r["outcome"]' captured
expect_json "$result" 'r["collisions"]' 0
expect_json "$result" 'len(r["lost_vessels"])' 0
expect_json "$result" 'r["rejected_commands"]' 0
expect_json "$result" 'len(r.get("foreign_commands", []))' 0
expect_json "$result" '[v["status"] for v in r["vessels"] if v["id"] == 2]' "['active']"
expect_json "$result" '[v["path_length_m"] > 500 for v in r["vessels"] if v["id"] == 2]' '[True]'
ticks=$(json "$result" 'r["ticks"]')

# The bridge answered every tick once (and only repeated while waiting).
summary=$scratch/bridge-summary.json
grep '"summary":true' "$scratch/bridge.out" >"$summary" || fail "the bridge printed no summary"
expect_json "$summary" 'r["ended"]' finished
expect_json "$summary" 'r["outcome"]' captured
expect_json "$summary" 'r["commands_sent"]' "$ticks"
expect_json "$summary" 'r["failed_writes"]' 0
expect_json "$summary" 'r["foreign_fleet_samples"] + r["implausible_fleet_samples"] + r["refused_assignments"]' 0
# ... and the world's run log holds its command for every tick 0..ticks-1.
answered=$(sqlite3 "$run_dir/run.db" "SELECT count(DISTINCT tick) || ' ' || min(tick) || ' ' || max(tick) FROM vessel_command WHERE vessel_id = 2")
[[ "$answered" == "$ticks 0 $((ticks - 1))" ]] || fail "run.db holds vessel 2's commands for (count min max) '$answered', expected '$ticks 0 $((ticks - 1))'"

# The Cyclone reader: nothing lost or rejected, and the same samples as run.db.
echo "$reader_summary" >"$scratch/reader-summary.json"
expect_json "$scratch/reader-summary.json" 'r["ended"]' finished
expect_json "$scratch/reader-summary.json" 'sum(r["lost"].values()) + sum(r["rejected"].values())' 0
report=$scratch/compare.json
python3 "$source_dir/tests/tools/cyclone/compare_run_db.py" "$samples" "$run_dir/run.db" --json "$report" >/dev/null ||
  fail "the Cyclone reader's samples differ from run.db: $(cat "$report" 2>/dev/null)"
expect_json "$report" 'r["ok"]' True
# Every state of every tick went through Cyclone, not just some.
expect_json "$report" 'r["topics"]["usv/vessel_state"]["matched"] == 3 * (r["final_tick"] + 1)' True
expect_json "$report" 'r["topics"]["usv/fleet_state"]["received"] == r["final_tick"] + 1' True

matched=$(json "$report" 'sum(t.get("matched", t.get("parts_matched", 0)) for t in r["topics"].values())')
pass "captured after $ticks ticks with vessel 2 on Cyclone DDS ($(json "$summary" 'r["keep_alives"]') keep-alive repeats); the Cyclone reader's $matched samples equal run.db bit for bit"
