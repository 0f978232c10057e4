#!/usr/bin/env bash
# Issue 11 test (c), per-vessel command authority under DDS-Security: during a secure run,
#  - agent-2's identity, writing in its own partition (vessel_2), commands vessel 1: the
#    world refuses it, counts it and names the writer (result.json unentitled_commands),
#    and the run is byte-identical to the plain run of the same seed;
#  - agent-2's identity cannot even create a command writer in vessel 1's partition
#    (its permissions allow vessel_2 only);
#  - a revoked identity (deploy/pki.sh --revoke) cannot join; it could just before, and
#    no other identity's files changed.
source "$(dirname "$0")/lib.sh"

scenario=$scratch/short.yaml
# Long enough (in wall time) for the probes to join before the run ends.
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 50; s["simulation"]["step_s"] = 0.02'
pki=$scratch/pki
"$source_dir/deploy/pki.sh" --out "$pki" --scenario "$scenario" >/dev/null || fail "pki.sh failed"
secure=(--secure --pki "$pki" --domain 94)

"$run_sh" "$scenario" --out "$scratch/reference" --domain 93 --timeout 300 >"$scratch/reference.out" 2>&1 ||
  fail "reference run failed: $(tail -5 "$scratch/reference.out")"

# The revocation candidate reads the run first (it can), so that its refusal later is the
# revocation's doing. Started before the run: on a loaded machine a late joiner's handshakes
# with every process of a running secure run can take long.
timeout -k 5 300 "$bin_dir/usv_topic" "${secure[@]}" --pki-identity bridge-3 echo usv/run_status --count 1 --timeout 280 \
  >"$scratch/before_revoke.jsonl" 2>"$scratch/before_revoke.err" &
before_revoke=$!
kill_at_exit "$before_revoke"
run_dir=$scratch/run
"$run_sh" "$scenario" --out "$run_dir" --timeout 300 "${secure[@]}" >"$scratch/run.out" 2>&1 &
launcher=$!
kill_at_exit "$launcher"
wait "$before_revoke" || fail "bridge-3 could not read before its revocation: $(tail -3 "$scratch/before_revoke.err")"
grep -q "^{" "$scratch/before_revoke.jsonl" || fail "bridge-3 read no sample before its revocation"

stray_status=0
timeout -k 5 200 "$bin_dir/usv_bridge_probe" --id 1 --partition-of 2 --scenario "$scenario" --stray-at 100 \
  "${secure[@]}" --pki-identity agent-2 >"$scratch/stray.jsonl" 2>"$scratch/stray.err" || stray_status=$?
((stray_status == 0)) || fail "agent-2's probe exited $stray_status: $(tail -3 "$scratch/stray.err")"
grep -q '"kind":"stray","written":true' "$scratch/stray.jsonl" || fail "agent-2's command for vessel 1 was not written"

# Vessel 1's partition is not agent-2's to write in: the writer is refused at creation.
wrong_status=0
timeout -k 5 60 "$bin_dir/usv_bridge_probe" --id 1 --scenario "$scenario" --stray-at 0 \
  "${secure[@]}" --pki-identity agent-2 >"$scratch/wrong.jsonl" 2>"$scratch/wrong.err" || wrong_status=$?
((wrong_status != 0)) || fail "agent-2's identity could write commands in vessel 1's partition"
grep -q "cannot create the data writer of topic 'usv/vessel_command'" "$scratch/wrong.err" ||
  fail "agent-2's probe in vessel_1 failed for another reason: $(tail -3 "$scratch/wrong.err")"

# Revoke bridge-3: only its permissions change.
others_before=$(cd "$pki" && find . -type f ! -path './identities/bridge-3/*' ! -name .lock -exec sha256sum {} + | sort)
"$source_dir/deploy/pki.sh" --out "$pki" --revoke bridge-3 >/dev/null || fail "pki.sh --revoke failed"
others_after=$(cd "$pki" && find . -type f ! -path './identities/bridge-3/*' ! -name .lock -exec sha256sum {} + | sort)
[[ "$others_before" == "$others_after" ]] || fail "pki.sh --revoke bridge-3 changed other files: $(diff <(echo "$others_before") <(echo "$others_after"))"
revoked_status=0
timeout -k 5 60 "$bin_dir/usv_topic" "${secure[@]}" --pki-identity bridge-3 echo usv/run_status --count 1 --timeout 15 \
  >"$scratch/revoked.jsonl" 2>"$scratch/revoked.err" || revoked_status=$?
((revoked_status == 2)) || fail "revoked bridge-3: usv_topic exited $revoked_status, expected 2 (refused): $(tail -3 "$scratch/revoked.err")"
# (Fast DDS logs its refusal on stdout too: a sample is a JSON line.)
! grep -q "^{" "$scratch/revoked.jsonl" || fail "revoked bridge-3 read samples"

launcher_status=0
wait "$launcher" || launcher_status=$?
((launcher_status == 0)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"
all_exited_zero "$run_dir"
result=$run_dir/result.json
expect_json "$result" 'r["security"]' dds-security
expect_json "$result" 'len(r["lost_vessels"])' 0
expect_json "$result" '[(u["vessel_id"], u["entitled_vessel"]) for u in r["unentitled_commands"]]' "[(1, 2)]"
expect_json "$result" 'r["unentitled_commands"][0]["count"] >= 1 and len(r["unentitled_commands"][0]["writer"]) > 20' True
expect_json "$result" 'r["foreign_commands"]' "[]"
cmp -s "$scratch/reference/trajectory.csv" "$run_dir/trajectory.csv" ||
  fail "the trajectory differs from the plain run of the same seed (agent-2's command for vessel 1 was applied?)"
pass "agent-2's command for vessel 1 refused ($(json "$result" 'r["unentitled_commands"][0]["writer"]')), its writer in vessel_1 refused, revoked bridge-3 kept out; trajectory identical over $(json "$result" 'r["ticks"]') ticks"
