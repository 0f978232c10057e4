#!/usr/bin/env bash
# A lock-step agent stopped (SIGSTOP) past the silence timeout is lost; once it runs again
# (SIGCONT) it is re-admitted, and the run goes on to its end. The ticks published while it
# was lost gave it no point, so the world must not wait for its answer to those: it owes
# answers from the tick after its re-admission (before that rule this run hung until
# run.sh's wall-clock limit). run.sh exits 5: a vessel was lost while its agent ran.
source "$(dirname "$0")/lib.sh"
scenario=$scratch/short_silence.yaml
scenario_variant "$source_dir/deploy/scenarios/paper_hunt_escape.yaml" "$scenario" '
s["simulation"]["agent_silence_timeout_s"] = 0.5'
run_dir=$scratch/run
"$run_sh" "$scenario" --out "$run_dir" --timeout 300 --progress-interval 0.1 >"$scratch/run.out" 2>&1 &
launcher=$!
wait_for_sim_time "$run_dir" 5 "$launcher"
victim=$(pid_in_run "$run_dir" agent_2)
kill -STOP "$victim"
until grep -q "vessel 2 lost (silent)" "$run_dir/world.log"; do
  kill -0 "$launcher" 2>/dev/null || { kill -CONT "$victim"; fail "the run ended before vessel 2 was lost: $(tail -5 "$scratch/run.out")"; }
  sleep 0.05
done
lost_line=$(grep -m1 "vessel 2 lost" "$run_dir/world.log")
kill -CONT "$victim"
status=0
wait "$launcher" || status=$?
result=$run_dir/result.json
outcome=$(json "$result" 'r["outcome"]')
[[ "$outcome" != failed ]] || fail "the run failed: $(json "$result" 'r.get("failure")') (see $run_dir)"
[[ $status -eq 5 ]] || fail "run.sh exited $status, expected 5 (a vessel lost while its agent ran) (see $scratch/run.out)"
expect_json "$result" '[(l["id"], l["reason"]) for l in r["lost_vessels"]]' "[(2, 'silent')]"
expect_json "$result" '2 in [v["id"] for v in r["readmitted_vessels"]]' True
all_exited_zero "$run_dir"
pass "vessel 2 stopped at 5 s sim time, '$lost_line', re-admitted; the run went on to '$outcome' at $(json "$result" 'r["sim_time_s"]') s"
