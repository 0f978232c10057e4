#!/usr/bin/env bash
# Lock-step runs give the same result whatever the load (docs/topics.md section 6): one
# run on the idle machine, then the same scenario and seed
#   (1) beside busy loops at 4x the cores, with agent 1 SIGSTOPped for 3 s three times;
#   (2) inside a cgroup (v1 cpu controller) whose quota is a quarter of one core.
# Each must end with the same outcome, no vessel lost, every process exit 0, and a
# trajectory.csv byte-identical to the idle run's. In (1) the recorder is SIGSTOPped for
# 3 s too: its run log must still hold every tick (the lock-step writers wait for it).
source "$(dirname "$0")/lib.sh"

scenario=$scratch/load.yaml
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" 's["simulation"]["time_limit_s"] = 30'
ticks=600

"$run_sh" "$scenario" --out "$scratch/idle" --domain 81 --timeout 600 >"$scratch/idle.out" 2>&1 ||
  fail "idle run: run.sh exited $?: $(tail -5 "$scratch/idle.out")"
expect_json "$scratch/idle/result.json" 'r["ticks"]' "$ticks"

compare_with_idle() {  # compare_with_idle RUN_DIR LABEL
  all_exited_zero "$1"
  expect_json "$1/result.json" 'len(r["lost_vessels"])' 0
  expect_json "$1/result.json" 'r["outcome"]' "$(json "$scratch/idle/result.json" 'r["outcome"]')"
  cmp -s "$scratch/idle/trajectory.csv" "$1/trajectory.csv" || fail "$2: trajectory.csv differs from the idle run's"
}

# last_tick RUN_DIR: the newest tick in the run's trajectory (the world writes each tick out).
last_tick() { tail -n 1 "$1/trajectory.csv" 2>/dev/null | cut -d, -f1 | grep -E '^[0-9]+$' || echo 0; }

# shm_ports: "name inode" of every Fast DDS shared-memory port segment (not the lock files).
shm_ports() { find /dev/shm -maxdepth 1 -regex '.*/fastrtps_port[0-9]+' -printf '%f %i\n' | sort; }

# --- (1) busy loops and SIGSTOP ---------------------------------------------------------
busy=()
for _ in $(seq $((4 * $(nproc)))); do
  bash -c 'while :; do :; done' &
  busy+=($!)
done
kill_at_exit "${busy[@]}"
"$run_sh" "$scenario" --out "$scratch/starved" --domain 82 --timeout 850 >"$scratch/starved.out" 2>&1 &
launcher=$!
kill_at_exit "$launcher"
stops=0
for at_tick in 100 250 400; do
  deadline=$((SECONDS + 400))
  while (($(last_tick "$scratch/starved") < at_tick)) && kill -0 "$launcher" 2>/dev/null && ((SECONDS < deadline)); do
    sleep 0.2
  done
  agent=$(pgrep -f -- "usv_agent --scenario $scenario --id 1" | head -n 1 || true)
  [[ -n $agent ]] || break
  victims=("$agent")
  if ((at_tick == 250)); then
    recorder=$(pgrep -f -- "usv_recorder .*--out $scratch/starved" | head -n 1 || true)
    [[ -n $recorder ]] && victims+=("$recorder")
  fi
  ports_before=$(shm_ports)
  [[ -n $ports_before ]] || fail "no shared-memory port in /dev/shm: the run does not use SHM, the check below proves nothing"
  kill -STOP "${victims[@]}"
  sleep 3
  # A port recreated while its listener was stopped is how Fast DDS 2.9.1 can leave a
  # process deaf to some writers for good (docs/deploy.md, "Shared memory").
  recreated=$(comm -23 <(echo "$ports_before") <(shm_ports) | cut -d' ' -f1 | tr '\n' ' ')
  kill -CONT "${victims[@]}"
  stops=$((stops + 1))
  [[ -z $recreated ]] || fail "shared-memory port(s) recreated across the 3 s stop at tick $at_tick: $recreated(healthy_check_timeout_ms of deploy/profiles/localhost.xml shorter than the stop?)"
done
status=0
wait "$launcher" || status=$?
kill "${busy[@]}" 2>/dev/null || true
((status == 0)) || fail "starved run: run.sh exited $status: $(tail -5 "$scratch/starved.out")"
((stops == 3)) || fail "agent 1 was stopped $stops time(s) only (the run ended first?)"
compare_with_idle "$scratch/starved" "beside $((4 * $(nproc))) busy loops with agent 1 stopped 3 x 3 s"
# The run log holds every tick once, though the recorder was stopped for 3 s.
logged=$(python3 -c 'import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); print(c.execute("select count(distinct tick), count(*) from run_status").fetchone())' "$scratch/starved/run.db")
[[ $logged == "($((ticks + 1)), $((ticks + 1)))" ]] || fail "run.db run_status holds (distinct ticks, rows) $logged, expected $((ticks + 1)) of each"
echo "ok: beside $((4 * $(nproc))) busy loops, agent 1 stopped 3 x 3 s: identical ($(json "$scratch/starved/result.json" 'r["wall_time_s"]') s wall, idle $(json "$scratch/idle/result.json" 'r["wall_time_s"]') s)"

# --- (2) a CPU quota ---------------------------------------------------------------------
cgroup=/sys/fs/cgroup/cpu/usv-load-$$
mkdir "$cgroup" || fail "cannot create the cgroup $cgroup (cgroup v1 cpu controller not mounted?)"
trap_cleanup_cgroup() { [[ -d $cgroup ]] && { cat "$cgroup/tasks" | xargs -r kill -KILL 2>/dev/null; sleep 0.2; rmdir "$cgroup"; } || true; }
echo 100000 >"$cgroup/cpu.cfs_period_us"
echo 25000 >"$cgroup/cpu.cfs_quota_us"
status=0
bash -c 'echo $$ >"$1/tasks" && shift && exec "$@"' quota "$cgroup" \
  "$run_sh" "$scenario" --out "$scratch/quota" --domain 83 --timeout 850 >"$scratch/quota.out" 2>&1 || status=$?
throttled=$(awk '$1 == "nr_throttled" { print $2 }' "$cgroup/cpu.stat")
trap_cleanup_cgroup
((status == 0)) || fail "quota run: run.sh exited $status: $(tail -5 "$scratch/quota.out")"
((throttled > 0)) || fail "the quota never throttled the run: it proves nothing"
compare_with_idle "$scratch/quota" "under a CPU quota of 25 % of one core"
pass "identical trajectories over $ticks ticks: idle, starved + SIGSTOP, and a 25 % CPU quota (throttled $throttled times, $(json "$scratch/quota/result.json" 'r["wall_time_s"]') s wall)"
