#!/usr/bin/env bash
# Issue 11 test (b): strangers on a secure run's domain. A peer without a certificate (the
# plain profile) and a peer with a certificate of another CA (a second deploy/pki.sh) read
# 0 samples, and none of their writes reach any process: the plain usv_forge writes every
# forgery of issue 11 (which the plain run counts, test forged_writes), a bridge probe of
# the other CA commands vessel 1; the run is byte-identical to the plain run of the same
# seed and nobody counted a refused sample. A reader of the fleet's own PKI, started the
# same way, does read (so the test can fail).
source "$(dirname "$0")/lib.sh"

scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 50; s["simulation"]["step_s"] = 0.02'
pki=$scratch/pki other=$scratch/other_pki
"$source_dir/deploy/pki.sh" --out "$pki" --scenario "$scenario" >/dev/null || fail "pki.sh failed"
"$source_dir/deploy/pki.sh" --out "$other" --scenario "$scenario" >/dev/null || fail "pki.sh (other CA) failed"
domain=96

"$run_sh" "$scenario" --out "$scratch/reference" --domain 95 --timeout 300 >"$scratch/reference.out" 2>&1 ||
  fail "reference run failed: $(tail -5 "$scratch/reference.out")"

# The strangers first: they are on the domain before the run starts and stay until after it.
timeout -k 5 300 "$bin_dir/usv_forge" --scenario "$scenario" --domain $domain --at 40 \
  >"$scratch/forge.jsonl" 2>"$scratch/forge.err" &
forger=$!
kill_at_exit "$forger"
timeout -k 5 240 "$bin_dir/usv_bridge_probe" --id 1 --scenario "$scenario" --stray-at 0 --domain $domain \
  --secure --pki "$other" >"$scratch/other_probe.jsonl" 2>"$scratch/other_probe.err" &
other_probe=$!
kill_at_exit "$other_probe"
readers=()
for who in plain other own; do
  case $who in
    plain) flags=(--domain $domain) ;;
    other) flags=(--domain $domain --secure --pki "$other") ;;
    own) flags=(--domain $domain --secure --pki "$pki") ;;
  esac
  # usv/run_status: written every tick from the start; the timeout only has to cover the
  # run's start-up on a loaded machine.
  timeout -k 5 300 "$bin_dir/usv_topic" "${flags[@]}" echo usv/run_status --count 1 --timeout 240 \
    >"$scratch/read_$who.jsonl" 2>"$scratch/read_$who.err" &
  readers+=($!)
  kill_at_exit $!
done

run_dir=$scratch/run
launcher_status=0
"$run_sh" "$scenario" --out "$run_dir" --domain $domain --timeout 300 --secure --pki "$pki" >"$scratch/run.out" 2>&1 ||
  launcher_status=$?
((launcher_status == 0)) || fail "run.sh exited $launcher_status: $(tail -5 "$scratch/run.out")"
# The run is over: the strangers have had every sample of it to read; stop them (a
# reader stopped before its --count exits 1, as on a timeout).
own_status=0
wait "${readers[2]}" || own_status=$?
kill -TERM "${readers[0]}" "${readers[1]}" "$other_probe" "$forger" 2>/dev/null || true
statuses=()
for pid in "${readers[0]}" "${readers[1]}"; do s=0; wait "$pid" || s=$?; statuses+=("$s"); done
statuses+=("$own_status")
((statuses[2] == 0)) || fail "the fleet's own tool identity read nothing (exit ${statuses[2]}): $(tail -3 "$scratch/read_own.err")"
grep -q "^{" "$scratch/read_own.jsonl" || fail "the fleet's own reader printed no sample"
for i in 0 1; do
  who=$([[ $i == 0 ]] && echo plain || echo other)
  ((statuses[i] == 1)) || fail "the $who reader exited ${statuses[i]}, expected 1 (stopped with 0 samples): $(tail -3 "$scratch/read_$who.err")"
  # (Fast DDS may log on stdout too: a sample is a JSON line.)
  ! grep -q "^{" "$scratch/read_$who.jsonl" || fail "the $who reader read $(grep -c "^{" "$scratch/read_$who.jsonl") sample(s)"
done
wait "$forger" || true
wait "$other_probe" || true
! grep -q '"written":true' "$scratch/other_probe.jsonl" || fail "the other CA's probe saw a tick and wrote a command"
! grep -q '"readers_matched":true' "$scratch/forge.jsonl" || fail "the forger's writers matched the run's readers"

all_exited_zero "$run_dir"
result=$run_dir/result.json
expect_json "$result" 'r["security"]' dds-security
expect_json "$result" 'len(r["lost_vessels"])' 0
expect_json "$result" 'r["foreign_commands"] == [] and r["unentitled_commands"] == [] and r["unknown_vessel_commands"] == 0' True
python3 - "$run_dir/run.db" <<'PY' || fail "the recorder refused samples: a stranger's write reached it"
import sqlite3, sys
meta = dict(sqlite3.connect(sys.argv[1]).execute("SELECT key, value FROM meta"))
assert int(meta["refused_samples"]) == 0, meta.get("refused_by_topic")
PY
cmp -s "$scratch/reference/trajectory.csv" "$run_dir/trajectory.csv" ||
  fail "the trajectory differs from the plain run of the same seed (a stranger's write was taken)"
pass "no-certificate and other-CA peers read 0 samples and reached nobody; the fleet's own reader read; trajectory identical over $(json "$result" 'r["ticks"]') ticks"
