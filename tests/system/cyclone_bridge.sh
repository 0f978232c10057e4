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
exec {reader_out}< <(exec "$bin_dir/usv_cyclone_reader" --out "$samples" --domain "$domain" --max-wall-s 450 \
  2>"$scratch/reader.err")
reader_pid=$!
kill_at_exit "$reader_pid"
read -r -t 60 -u "$reader_out" line || fail "usv_cyclone_reader did not start: $(tail -3 "$scratch/reader.err")"
[[ "$line" == ready ]] || fail "usv_cyclone_reader said '$line' instead of ready"

# Then the bridge, before the run's Fast DDS participants: a Fast DDS participant that
# starts within ~0.1 s before a Cyclone one was seen to be discovered by it only 1.5-11 s
# later (docs/cyclone.md), and the recorder or the reader then missed the first ticks. The
# bridge answers only once the world, the recorder and the Cyclone reader (which reads
# commands too) have matched its command writer: with 2, the world and the Cyclone reader
# sufficed, and in one CI run the recorder had vessel 2's commands from tick 499 on only.
exec {bridge_out}< <(exec "$bin_dir/usv_cyclone_bridge" --id 2 --domain "$domain" --max-surge 15 --max-wall-s 420 \
  --command-readers 3 2>"$scratch/bridge.err")
bridge=$!
kill_at_exit "$bridge"
read -r -t 60 -u "$bridge_out" line || fail "usv_cyclone_bridge did not start: $(tail -3 "$scratch/bridge.err")"
[[ "$line" == ready ]] || fail "usv_cyclone_bridge said '$line' instead of ready"

# The world's first tick waits for the fleet-state readers of the bridge and the Cyclone reader
# (--expect-readers 2): once the world has matched them, Cyclone has seen the world, which in
# one CI run the Cyclone reader did only at tick ~545 and so lacked the world's first ticks.
"$run_sh" "$scenario" --out "$run_dir" --domain "$domain" --external 2 --expect-readers 2 --timeout 400 >"$scratch/run.out" 2>&1 &
launcher=$!
kill_at_exit "$launcher"

launcher_status=0
wait "$launcher" || launcher_status=$?
((launcher_status == 0)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"
bridge_status=0
wait "$bridge" || bridge_status=$?
cat <&"$bridge_out" >"$scratch/bridge.out"
((bridge_status == 0)) || fail "usv_cyclone_bridge exited $bridge_status: $(tail -5 "$scratch/bridge.err")"
read -r -t 60 -u "$reader_out" reader_summary || fail "usv_cyclone_reader printed no summary: $(tail -3 "$scratch/reader.err")"
reader_status=0
wait "$reader_pid" || reader_status=$?
((reader_status == 0)) || fail "usv_cyclone_reader exited $reader_status: $(tail -3 "$scratch/reader.err")"
grep -q "no agent for vessel(s) 2" "$scratch/run.out" || fail "run.sh did not report vessel 2 as external"

# The run folder, the bridge's and the reader's summaries, and the reader's samples against
# run.db, checked in one go (one Python start: on a loaded machine each costs seconds).
all_exited_zero "$run_dir"
grep '"summary":true' "$scratch/bridge.out" >"$scratch/bridge-summary.json" || fail "the bridge printed no summary"
echo "$reader_summary" >"$scratch/reader-summary.json"
report=$scratch/compare.json
python3 "$source_dir/tests/tools/cyclone/compare_run_db.py" "$scratch/cyclone_samples.jsonl" "$run_dir/run.db" \
  --json "$report" >/dev/null || fail "the Cyclone reader's samples differ from run.db: $(cat "$report" 2>/dev/null)"
checked=$(python3 - "$run_dir" "$scratch" <<'PY'
import json, sqlite3, sys
run_dir, scratch = sys.argv[1], sys.argv[2]
load = lambda path: json.load(open(path))
result, procs = load(f"{run_dir}/result.json"), load(f"{run_dir}/processes.json")
bridge, reader = load(f"{scratch}/bridge-summary.json"), load(f"{scratch}/reader-summary.json")
report = load(f"{scratch}/compare.json")
ticks = result["ticks"]
vessel2 = [v for v in result["vessels"] if v["id"] == 2]
answered = sqlite3.connect(f"{run_dir}/run.db").execute(
    "SELECT count(DISTINCT tick), min(tick), max(tick) FROM vessel_command WHERE vessel_id = 2").fetchone()
topics = report["topics"]
checks = {
    # The run: captured, clean, vessel 2 in the hunt to the end, no agent for it.
    "processes": sorted(procs) == ["agent_1", "agent_3", "coordinator", "recorder", "world"],
    "outcome captured": result["outcome"] == "captured",
    "no collision": result["collisions"] == 0,
    "no vessel lost": result["lost_vessels"] == [],
    "no rejected or foreign command": result["rejected_commands"] == 0 and not result.get("foreign_commands"),
    "vessel 2 active and moved": [(v["status"], v["path_length_m"] > 500) for v in vessel2] == [("active", True)],
    # The bridge answered every tick once, and the world has each answer.
    "bridge finished": bridge["ended"] == "finished" and bridge["outcome"] == "captured",
    "bridge answered every tick": bridge["commands_sent"] == ticks and bridge["failed_writes"] == 0,
    "bridge refused nothing": bridge["foreign_fleet_samples"] + bridge["implausible_fleet_samples"]
                              + bridge["refused_assignments"] == 0,
    # From the recorder's first one on, without a gap: the Fast DDS recorder may match the
    # Cyclone writer on its side after the bridge saw it matched (docs/cyclone.md), and a
    # volatile command sent before that never reaches it. The world had every one (above).
    "run.db has vessel 2's commands from its first to the last tick":
        answered[0] == answered[2] - answered[1] + 1 and answered[2] == ticks - 1,
    # The reader: nothing lost, every sample equal to run.db, every tick of the states.
    "reader finished": reader["ended"] == "finished",
    "reader lost nothing": sum(reader["lost"].values()) + sum(reader["rejected"].values()) == 0,
    "samples equal run.db": report["ok"],
    "every vessel state": topics["usv/vessel_state"]["matched"] == 3 * (report["final_tick"] + 1),
    "every fleet state": topics["usv/fleet_state"]["received"] == report["final_tick"] + 1,
    "final tick is the run's": report["final_tick"] == ticks,
}
failed = [name for name, ok in checks.items() if not ok]
if failed:
    print("failed checks: " + ", ".join(failed) + f"; answered {answered}; bridge {bridge}", file=sys.stderr)
    sys.exit(1)
matched = sum(t.get("matched", t.get("parts_matched", 0)) for t in topics.values())
late = {v: d["from_tick"] for v, d in topics["usv/vessel_command"]["before_both_matched"].items() if d["from_tick"]}
coordinator_from = max(d["from_tick"] or 0 for d in topics["usv/hunt_status"]["before_both_matched"].values())
print(f"captured after {ticks} ticks with vessel 2 on Cyclone DDS ({bridge['keep_alives']} keep-alive repeats); "
      f"the Cyclone reader's {matched} samples equal run.db bit for bit (commands compared from tick {late or 0}, "
      f"the coordinator's topics from tick {coordinator_from})")
PY
) || fail "see above (run folder $run_dir)"
pass "$checked"
