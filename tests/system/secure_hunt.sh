#!/usr/bin/env bash
# Issue 11 test (a): the default hunt with DDS-Security (run.sh --secure: the PKI made on
# first use in the run folder) is captured with the same result as the plain run of the
# same seed: outcome, capture time and the trajectory, byte for byte.
source "$(dirname "$0")/lib.sh"

scenario=$source_dir/deploy/scenarios/default.yaml
"$run_sh" "$scenario" --out "$scratch/plain" --domain 91 --timeout 600 >"$scratch/plain.out" 2>&1 ||
  fail "plain run: run.sh exited $?: $(tail -5 "$scratch/plain.out")"
"$run_sh" "$scenario" --out "$scratch/secure" --domain 92 --timeout 600 --secure >"$scratch/secure.out" 2>&1 ||
  fail "secure run: run.sh exited $?: $(tail -5 "$scratch/secure.out")"
all_exited_zero "$scratch/secure"
[[ -f "$scratch/secure/pki/identities/world/cert.pem" && -f "$scratch/secure/pki/governance.p7s" ]] ||
  fail "run.sh --secure made no PKI in the run folder"
[[ $(stat -c %a "$scratch/secure/pki/identities/agent-1/key.pem") == 600 ]] || fail "agent-1's key is not 0600"

expect_json "$scratch/secure/result.json" 'r["security"]' dds-security
expect_json "$scratch/plain/result.json" 'r["security"]' none
expect_json "$scratch/secure/result.json" 'r["outcome"]' captured
for key in outcome capture_time_s ticks; do
  expect_json "$scratch/secure/result.json" "r['$key']" "$(json "$scratch/plain/result.json" "r['$key']")"
done
plain_hash=$(sha256sum <"$scratch/plain/trajectory.csv" | cut -c1-16)
secure_hash=$(sha256sum <"$scratch/secure/trajectory.csv" | cut -c1-16)
[[ "$plain_hash" == "$secure_hash" ]] || fail "trajectory.csv differs: plain $plain_hash, secure $secure_hash"
pass "secure hunt captured at t=$(json "$scratch/secure/result.json" 'r["capture_time_s"]') s like the plain run, trajectory $secure_hash in both; wall $(json "$scratch/plain/result.json" 'r["wall_time_s"]') s plain, $(json "$scratch/secure/result.json" 'r["wall_time_s"]') s secure"
