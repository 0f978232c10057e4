#!/usr/bin/env bash
# Two hosts on one machine: network namespaces usvA (world and coordinator, started by
# run.sh --host-network --external 1,2,3) and usvB (the three agents), joined by a veth
# pair 10.213.0.1 <-> 10.213.0.2 that only these two namespaces see. Every process uses
# the multi-host profile; a short run must end with every process exit 0 and no vessel
# lost, every UDP socket on the veth or loopback addresses, and the traffic over the veth.
#
# Each namespace also gets its own /dev/shm (unshare -m + tmpfs), like two real hosts:
# Fast DDS shared memory is not separated by network namespaces, so without this the two
# sides could talk through /dev/shm and the test would prove nothing about UDP.
#
# MULTIHOST_DISCOVERY=server (multihost_discovery_server.sh) does the same through a
# discovery server (fast-discovery-server in usvA) with discovery_server.xml adapted to
# the veth addresses.
#
# MULTIHOST_LOSS_PERCENT=P (multihost_loss10.sh, multihost_loss30.sh) drops P % of the UDP
# datagrams arriving on each veth, at random (nftables in both namespaces; tc netem is not
# available here), and checks that the lock-step run is byte-identical to one on this
# machine's loopback without loss: only slower. MULTIHOST_MODE=realtime
# (multihost_realtime_loss10.sh): in real time, that no vessel is lost.
#
# Runs inside deploy/isolated.sh (ctest does it): the namespaces are created inside its
# private network namespace, so nothing can reach the host's network, and its private
# mount namespace takes the tmpfs on /run that `ip netns` needs. It refuses to run elsewhere.
source "$(dirname "$0")/lib.sh"

discovery=${MULTIHOST_DISCOVERY:-multicast}
loss_percent=${MULTIHOST_LOSS_PERCENT:-0}
time_mode=${MULTIHOST_MODE:-lockstep}
[[ $time_mode == lockstep || $time_mode == realtime ]] || fail "MULTIHOST_MODE must be lockstep or realtime"
[[ $loss_percent =~ ^[0-9]+$ && $loss_percent -lt 100 ]] || fail "MULTIHOST_LOSS_PERCENT must be 0..99"
[[ $discovery == multicast || $discovery == server ]] || fail "MULTIHOST_DISCOVERY must be multicast or server"
interfaces=$(ip -o link show | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }')
[[ "$interfaces" == lo ]] || fail "run inside deploy/isolated.sh: interfaces other than lo exist here ($(echo $interfaces))"

ns_a=usvA ns_b=usvB
addr_a=10.213.0.1 addr_b=10.213.0.2
domain=61
wall_limit=$((120 + 10 * loss_percent))  # s, for the run; every process below is bounded by it or by timeout(1)

cleanup_namespaces() {
  local pid
  for pid in $(jobs -p); do kill -TERM "$pid" 2>/dev/null || true; done
  sleep 0.5
  for pid in $(jobs -p); do kill -KILL "$pid" 2>/dev/null || true; done
  ip netns del "$ns_a" 2>/dev/null || true
  ip netns del "$ns_b" 2>/dev/null || true
}
trap 'status=$?; cleanup_namespaces; if ((status == 0)); then rm -rf "$scratch"; else echo "kept run folders in $scratch"; fi' EXIT

# --- the two hosts ---------------------------------------------------------------------
mount -t tmpfs -o mode=755 tmpfs /run || fail "cannot mount a tmpfs on /run (not in isolated.sh's mount namespace?)"
mkdir -p /run/netns
ip netns add "$ns_a"
ip netns add "$ns_b"
ip link add vethA type veth peer name vethB
ip link set vethA netns "$ns_a"
ip link set vethB netns "$ns_b"
ip -n "$ns_a" addr add "$addr_a/24" dev vethA
ip -n "$ns_b" addr add "$addr_b/24" dev vethB
for ns in "$ns_a" "$ns_b"; do ip -n "$ns" link set lo up; done
ip -n "$ns_a" link set vethA up
ip -n "$ns_b" link set vethB up
# No route is needed for multicast discovery: Fast DDS sends it out of each interface it
# uses (measured: with or without a 224.0.0.0/4 route on the veth, the same run).
[[ -z "$(ip -o link show | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }' | grep -v '^lo$')" ]] ||
  fail "an interface was left in the outer namespace"
if ((loss_percent > 0)); then
  for side in A B; do
    ns=usv$side
    ip netns exec "$ns" nft -f - <<NFT || fail "cannot add the loss rule in $ns (nftables installed?)"
table inet usvloss {
  chain incoming {
    type filter hook input priority 0; policy accept;
    iifname "veth$side" meta l4proto udp numgen random mod 100 < $loss_percent counter drop
  }
}
NFT
  done
fi

# ns_exec NS CMD...: runs CMD in network namespace NS with a private /dev/shm.
ns_exec() {
  local ns=$1; shift
  ip netns exec "$ns" unshare --mount --propagation private \
    bash -c 'mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs /dev/shm && exec "$@"' ns-shm "$@"
}

# --- profiles --------------------------------------------------------------------------
scenario=$scratch/short.yaml
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" "s['simulation']['time_limit_s'] = ${MULTIHOST_TIME_LIMIT_S:-20}; s['simulation']['mode'] = '$time_mode'"
# make_profile SIDE FILE: a copy of deploy/profiles/FILE (with topics_qos.xml next to it) in
# $scratch/profiles_SIDE, edited by the sed script on stdin; prints its path.
make_profile() {
  local dir=$scratch/profiles_$1
  mkdir -p "$dir"
  cp "$source_dir/deploy/profiles/topics_qos.xml" "$dir/"
  sed -f - "$source_dir/deploy/profiles/$2" >"$dir/$2"
  echo "$dir/$2"
}
if [[ $discovery == multicast ]]; then
  # multihost.xml with its interface whitelist put in, as docs/deploy.md says for a host
  # with several cards: this host's veth address and 127.0.0.1. Without it Fast DDS binds
  # its unicast sockets to 0.0.0.0, every interface of the host.
  for side in a b; do
    own=$addr_a; [[ $side == b ]] && own=$addr_b
    profile=$(make_profile "$side" multihost.xml <<SED
/<!-- To use only one network card/,/-->/c\\
        <interfaceWhiteList><address>$own</address><address>127.0.0.1</address></interfaceWhiteList>
SED
)
    grep -q "<address>$own</address><address>127.0.0.1</address>" "$profile" ||
      fail "could not put the interface whitelist into multihost.xml (its commented example changed?)"
    [[ $side == a ]] && profile_a=$profile || profile_b=$profile
  done
fi
if [[ $discovery == server ]]; then
  # discovery_server.xml for two hosts, as its header says: the server's address in both
  # profiles, and each side's clients whitelisted to their own address.
  for side in a b; do
    own=$addr_a; [[ $side == b ]] && own=$addr_b
    profile=$(make_profile "$side" discovery_server.xml <<SED
s|<address>127.0.0.1</address><port>11811</port>|<address>$addr_a</address><port>11811</port>|
s|<address>127.0.0.1</address>|<address>$own</address>|g
SED
)
    ! grep -q "<address>127.0.0.1</address>" "$profile" || fail "a 127.0.0.1 address is left in $profile"
    [[ $side == a ]] && profile_a=$profile || profile_b=$profile
  done
fi

# --- host A: (discovery server,) world and coordinator ---------------------------------
run_dir=$scratch/run
cat >"$scratch/host_a.sh" <<'SH'
# host_a.sh DISCOVERY PROFILE RUN.SH SCENARIO RUN_DIR DOMAIN WALL_LIMIT
set -u
discovery=$1 profile=$2 run_sh=$3 scenario=$4 run_dir=$5 domain=$6 wall_limit=$7
mkdir -p "$run_dir"
server=""
if [[ $discovery == server ]]; then
  # fast-discovery-server itself: the `fastdds discovery` front-end does not pass signals
  # on. It is bounded by the kill below and by isolated.sh's pid namespace.
  fast-discovery-server -x "usv.discovery_server@$profile" >"$run_dir/server.log" 2>&1 &
  server=$!
  sleep 0.5
fi
status=0
# Real time over a lossy link: the run log cannot be complete (a late sample is dropped,
# not repeated, and the recorder says so), so that run goes without the recorder.
record_flag=""
[[ $(grep -c "mode: realtime" "$scenario") -gt 0 ]] && record_flag=--no-record
USV_DDS_PROFILE=$profile "$run_sh" "$scenario" --host-network --external 1,2,3 --out "$run_dir" $record_flag \
  --domain "$domain" --timeout "$wall_limit" || status=$?
if [[ -n $server ]]; then
  # It shuts down cleanly (exit 0) on SIGINT; SIGTERM kills it (exit 143).
  kill -INT "$server" 2>/dev/null
  for _ in $(seq 50); do kill -0 "$server" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$server" 2>/dev/null
  server_status=0
  wait "$server" || server_status=$?
  echo "$server_status" >"$run_dir/server_exit.txt"
fi
exit "$status"
SH
ns_exec "$ns_a" bash "$scratch/host_a.sh" "$discovery" "$profile_a" "$run_sh" "$scenario" "$run_dir" "$domain" \
  "$wall_limit" >"$scratch/host_a.out" 2>&1 &
host_a=$!

# --- host B: the three agents ----------------------------------------------------------
agents_dir=$scratch/agents
mkdir -p "$agents_dir"
cat >"$scratch/host_b.sh" <<'SH'
# host_b.sh BIN_DIR PROFILE SCENARIO OUT_DIR DOMAIN WALL_LIMIT IDS...
set -u
bin_dir=$1 profile=$2 scenario=$3 out_dir=$4 domain=$5 wall_limit=$6; shift 6
declare -A pid_of=()
for id in "$@"; do
  timeout -k 5 "$wall_limit" "$bin_dir/usv_agent" --scenario "$scenario" --id "$id" --dds-profile "$profile" \
    --domain "$domain" >"$out_dir/agent_$id.log" 2>&1 &
  pid_of[$id]=$!
  sleep 0.05
done
for id in "$@"; do
  status=0
  wait "${pid_of[$id]}" || status=$?
  echo "agent_$id $status" >>"$out_dir/exit_codes.txt"
done
SH
ns_exec "$ns_b" bash "$scratch/host_b.sh" "$bin_dir" "$profile_b" "$scenario" "$agents_dir" "$domain" \
  "$wall_limit" 1 2 3 >"$scratch/host_b.out" 2>&1 &
host_b=$!

# --- while the run goes on: which sockets are open on each side --------------------------
# Snapshots every 0.2 s from the start (a short lock-step run may take only a few seconds).
snapshots=0
deadline=$((SECONDS + wall_limit + 60))
while kill -0 "$host_a" 2>/dev/null && ((SECONDS < deadline)); do
  ip netns exec "$ns_a" ss -u -a -n -p >"$scratch/ss_a.$snapshots.txt" 2>&1 || true
  ip netns exec "$ns_b" ss -u -a -n -p >"$scratch/ss_b.$snapshots.txt" 2>&1 || true
  snapshots=$((snapshots + 1))
  sleep 0.2
done
kill -0 "$host_a" 2>/dev/null && fail "host A still running after $((wall_limit + 60)) s"

status_a=0
wait "$host_a" || status_a=$?
status_b=0
wait "$host_b" || status_b=$?
((status_a == 0)) || fail "host A (run.sh) exited $status_a: $(tail -5 "$scratch/host_a.out")"
((status_b == 0)) || fail "host B exited $status_b: $(cat "$scratch/host_b.out")"

# --- every process exited 0, no vessel lost ---------------------------------------------
result=$run_dir/result.json
all_exited_zero "$run_dir"
if [[ $time_mode == realtime ]]; then
  expect_json "$run_dir/processes.json" 'sorted(r.keys())' "['coordinator', 'world']"
else
  expect_json "$run_dir/processes.json" 'sorted(r.keys())' "['coordinator', 'recorder', 'world']"
fi
bad_agents=$(awk '$2 != 0' "$agents_dir/exit_codes.txt")
[[ -z "$bad_agents" && $(wc -l <"$agents_dir/exit_codes.txt") -eq 3 ]] ||
  fail "agents on host B: $(tr '\n' ' ' <"$agents_dir/exit_codes.txt") (logs in $agents_dir)"
if [[ $discovery == server ]]; then
  [[ $(cat "$run_dir/server_exit.txt") == 0 ]] || fail "fast-discovery-server exited $(cat "$run_dir/server_exit.txt")"
fi
expect_json "$result" 'r["outcome"] in ("timeout", "captured")' True
expect_json "$result" 'len(r["lost_vessels"])' 0
expect_json "$result" 'r["collisions"]' 0
expect_json "$result" 'r["rejected_commands"]' 0
expect_json "$result" 'all(v["status"] == "active" and v["path_length_m"] > 100 for v in r["vessels"])' True

# --- sockets on the veth and loopback addresses only -------------------------------------
# check_sockets ADDRESSES PROCESS... -- SNAPSHOT...: every UDP socket in the snapshots is
# bound to one of ADDRESSES (comma-separated; so never to the wildcard 0.0.0.0), and each
# PROCESS named was seen with sockets.
check_sockets() {
  python3 - "$@" <<'PY'
import sys
args = sys.argv[1:]
allowed = set(args[0].split(","))
names, files = args[1:args.index("--")], args[args.index("--") + 1:]
seen, bad, count = set(), set(), 0
for path in files:
    for line in open(path).read().splitlines():
        cols = line.split()
        if len(cols) < 5 or cols[0] == "State":
            continue
        count += 1
        address = cols[3].rsplit(":", 1)[0].strip("[]").split("%")[0]
        for name in names:
            if f'"{name}"' in line:
                seen.add(name)
        if address not in allowed:
            bad.add(line)
missing = [n for n in names if n not in seen]
if missing:
    sys.exit(f"no socket of {', '.join(missing)} in {len(files)} snapshot(s)")
if bad:
    sys.exit("sockets on other addresses:\n" + "\n".join(sorted(bad)))
print(f"{count} socket entries in {len(files)} snapshots, all on {', '.join(sorted(allowed))}")
PY
}
# Multicast discovery: the whitelisted veth address and 127.0.0.1, and the group 239.255.0.1
# for the multicast receive socket. Discovery server: the veth address only.
procs_a=(usv_world usv_coordinator)
allowed_a=$addr_a,127.0.0.1,239.255.0.1 allowed_b=$addr_b,127.0.0.1,239.255.0.1
if [[ $discovery == server ]]; then
  procs_a+=(fast-discovery-)  # the 15-character process name
  allowed_a=$addr_a allowed_b=$addr_b
fi
check_sockets "$allowed_a" "${procs_a[@]}" -- "$scratch"/ss_a.*.txt || fail "host A sockets (see $scratch/ss_a.*.txt)"
check_sockets "$allowed_b" usv_agent -- "$scratch"/ss_b.*.txt || fail "host B sockets (see $scratch/ss_b.*.txt)"

# --- the traffic went over the veth (UDP), not through shared memory -----------------
# Each tick the world sends host B the states and gets three commands back: thousands of
# packets each way over 400 ticks.
read -r tx_packets rx_packets < <(ip -n "$ns_a" -s -j link show vethA |
  python3 -c 'import json,sys; s=json.load(sys.stdin)[0]["stats64"]; print(s["tx"]["packets"], s["rx"]["packets"])')
ticks=$(json "$result" 'r["ticks"]')
((tx_packets > 2 * ticks && rx_packets > 2 * ticks)) ||
  fail "only $tx_packets packets sent and $rx_packets received on host A's veth over $ticks ticks"
if ((loss_percent > 0)) && [[ $time_mode == realtime ]]; then
  # Real time does not wait: a lost sample is late, not repeated; what must hold is that no
  # vessel is lost (checked above) and the world kept its steps.
  dropped=0
  for ns in "$ns_a" "$ns_b"; do
    n=$(ip netns exec "$ns" nft list table inet usvloss | awk '/counter/ { for (i = 1; i < NF; i++) if ($i == "packets") print $(i + 1) }')
    dropped=$((dropped + n))
  done
  ((dropped > 0)) || fail "the loss rules dropped nothing"
  pass "real time with $loss_percent % UDP loss between two namespaces ($dropped datagrams dropped): no vessel lost over $ticks ticks, lateness p99 $(json "$result" 'r["timing"]["tick_lateness_s"]["p99"]') s, $(json "$result" 'r["timing"]["late_ticks"]') late tick(s)"
  exit 0
fi
if ((loss_percent > 0)); then
  dropped=0
  for ns in "$ns_a" "$ns_b"; do
    n=$(ip netns exec "$ns" nft list table inet usvloss | awk '/counter/ { for (i = 1; i < NF; i++) if ($i == "packets") print $(i + 1) }')
    dropped=$((dropped + n))
  done
  ((dropped > 0)) || fail "the loss rules dropped nothing"
  # The same scenario on this namespace's loopback, no loss: the reference.
  "$run_sh" "$scenario" --out "$scratch/reference" --domain $((domain + 1)) --timeout 300 >"$scratch/reference.out" 2>&1 ||
    fail "reference run failed: $(tail -5 "$scratch/reference.out")"
  cmp -s "$scratch/reference/trajectory.csv" "$run_dir/trajectory.csv" ||
    fail "with $loss_percent % loss the trajectory differs from the run without loss"
  pass "$loss_percent % UDP loss between two namespaces ($dropped datagrams dropped): trajectory identical to the lossless run over $ticks ticks, no vessel lost, $(json "$result" 'r["wall_time_s"]') s wall (lossless $(json "$scratch/reference/result.json" 'r["wall_time_s"]') s)"
  exit 0
fi
pass "$discovery discovery across two namespaces: outcome $(json "$result" 'r["outcome"]') after $ticks ticks, no vessel lost; vethA tx $tx_packets / rx $rx_packets packets"
