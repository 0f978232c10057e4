#!/usr/bin/env bash
# A bridge in place of an agent: run.sh --external 2 starts no agent for vessel 2, and
# usv_bridge_probe plays it in lock-step over DDS, sending each kind of bad command of
# docs/topics.md section 7 once, at distinct ticks. The world must reject exactly those,
# name each reason in its log, keep waiting for (and applying) the valid answers, and end
# the run cleanly with vessel 2 active and moved.
source "$(dirname "$0")/lib.sh"

scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 20'
domain=52
run_dir=$scratch/run
probe_out=$scratch/probe.jsonl
bad="nan-surge@20,inf-yaw-rate@40,surge-above-max@60,negative-surge@80,heading-out-of-range@100"
bad+=",unknown-mode@120,unknown-vessel@140,future-tick@160"

"$run_sh" "$scenario" --out "$run_dir" --domain "$domain" --external 2 --timeout 150 >"$scratch/run.out" 2>&1 &
launcher=$!
probe_status=0
timeout -k 5 180 "$bin_dir/usv_bridge_probe" --id 2 --scenario "$scenario" --domain "$domain" --bad "$bad" \
  --max-wall-s 170 >"$probe_out" 2>"$scratch/probe.err" || probe_status=$?
launcher_status=0
wait "$launcher" || launcher_status=$?
((launcher_status == 0)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"
((probe_status == 0)) || fail "usv_bridge_probe exited $probe_status: $(tail -5 "$scratch/probe.err")"
grep -q "no agent for vessel(s) 2" "$scratch/run.out" || fail "run.sh did not report vessel 2 as external"

result=$run_dir/result.json
all_exited_zero "$run_dir"
expect_json "$run_dir/processes.json" 'sorted(r.keys())' "['agent_1', 'agent_3', 'coordinator', 'recorder', 'world']"
expect_json "$result" 'r["outcome"] in ("timeout", "captured")' True
expect_json "$result" 'r["collisions"]' 0
expect_json "$result" 'len(r["lost_vessels"])' 0

# What the probe sent: one line per command, then a summary with the world's last status.
summary=$scratch/probe-summary.json
grep '"summary":true' "$probe_out" >"$summary" || fail "the probe printed no summary: $(tail -3 "$probe_out")"
expect_json "$summary" 'r["finished"]' True
expect_json "$summary" 'r["failed_writes"]' 0
expect_json "$summary" 'r["bad_sent"]' 8
sent_bad=$(grep -c '"kind":"' "$probe_out" | tr -d ' ')
sent_valid=$(grep -c '"kind":"valid"' "$probe_out" | tr -d ' ')
sent_bad=$((sent_bad - sent_valid))
((sent_bad == 8)) || fail "the probe printed $sent_bad bad commands, expected 8"
for kind in nan-surge inf-yaw-rate surge-above-max negative-surge heading-out-of-range unknown-mode unknown-vessel future-tick; do
  [[ $(grep -c "\"kind\":\"$kind\"" "$probe_out") -eq 1 ]] || fail "the probe did not send $kind exactly once"
done

# The world rejected exactly those, in RunStatus and in result.json.
expect_json "$result" 'r["rejected_commands"]' "$sent_bad"
expect_json "$summary" 'r["last_status"]["rejected_commands"]' "$sent_bad"
expect_json "$summary" 'r["last_status"]["finished"]' True

# ... naming each reason.
log=$run_dir/world.log
expect_reason() {  # expect_reason COUNT TEXT
  local got
  got=$(grep -cF -- "$2" "$log" || true)
  [[ "$got" -eq "$1" ]] || fail "world.log names '$2' $got time(s), expected $1"
}
expect_reason 1 "rejected command at tick 20: vessel 2: non-finite value"
expect_reason 1 "rejected command at tick 40: vessel 2: non-finite value"
expect_reason 1 "rejected command at tick 60: vessel 2: surge outside [0, max_surge_mps]"
expect_reason 1 "rejected command at tick 80: vessel 2: surge outside [0, max_surge_mps]"
expect_reason 1 "rejected command at tick 100: vessel 2: heading outside [-pi, pi]"
expect_reason 1 "rejected command at tick 120: vessel 2: unknown command mode 7"
expect_reason 1 "rejected command at tick 140: unknown vessel id 999"
expect_reason 1 "refused command for tick 165 from vessel 2: that tick has not been published"
rejections=$(grep -cE "rejected command|refused command" "$log" || true)
((rejections == 8)) || fail "world.log has $rejections rejections, expected 8"

# Vessel 2 stayed in the hunt and moved under the valid commands: 5 m/s for about 20 s,
# towards the target.
expect_json "$result" '[v["status"] for v in r["vessels"] if v["id"] == 2]' "['active']"
expect_json "$result" '[v["path_length_m"] > 60 for v in r["vessels"] if v["id"] == 2]' '[True]'
python3 - "$run_dir/trajectory.csv" <<'PY' || fail "vessel 2 did not close on the target (trajectory.csv)"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def at(tick, vid):
    return next(r for r in rows if int(r["tick"]) == tick and int(r["id"]) == vid)
last = max(int(r["tick"]) for r in rows)
def gap(tick):
    v, t = at(tick, 2), at(tick, 0)
    return math.hypot(float(v["x_m"]) - float(t["x_m"]), float(v["y_m"]) - float(t["y_m"]))
print(f"vessel 2 to target: {gap(0):.1f} m at tick 0, {gap(last):.1f} m at tick {last}")
sys.exit(0 if gap(last) < gap(0) - 50 else 1)
PY
pass "8 bad commands from the bridge rejected and named; outcome $(json "$result" 'r["outcome"]') after $(json "$result" 'r["ticks"]') ticks, vessel 2 active, $sent_valid valid commands"
