#!/usr/bin/env bash
# Issue 11 test (d): no plaintext on the wire. Two network namespaces joined by a veth
# (10.213.1.1 <-> 10.213.1.2, seen by these two only), UDP only (secure_udp.xml: no shared
# memory, which would bypass the wire), tcpdump on the veth. usv_world in A publishes the
# obstacle map of a scenario with a distinctive name; usv_topic in B reads it. With the
# profile's security properties removed (plain), the name is in the captured UDP payloads;
# with them (secure) the reader still gets the map but the name, and the island names, are
# in no packet.
source "$(dirname "$0")/lib.sh"

command -v tcpdump >/dev/null || fail "tcpdump not installed (deploy/setup.sh)"
interfaces=$(ip -o link show | awk -F': ' '{ sub(/@.*/, "", $2); print $2 }')
[[ "$interfaces" == lo ]] || fail "run inside deploy/isolated.sh: interfaces other than lo exist here ($(echo $interfaces))"
ns_a=usvSecA ns_b=usvSecB addr_a=10.213.1.1 addr_b=10.213.1.2
cleanup() {
  local pid
  for pid in $(jobs -p); do kill -TERM "$pid" 2>/dev/null || true; done
  sleep 0.3
  for pid in $(jobs -p); do kill -KILL "$pid" 2>/dev/null || true; done
  ip netns del "$ns_a" 2>/dev/null || true
  ip netns del "$ns_b" 2>/dev/null || true
}
trap 'status=$?; cleanup; if ((status == 0)); then rm -rf "$scratch"; else echo "kept run folders in $scratch"; fi' EXIT
mount -t tmpfs -o mode=755 tmpfs /run || fail "cannot mount a tmpfs on /run (not in isolated.sh's mount namespace?)"
mkdir -p /run/netns
ip netns add "$ns_a"; ip netns add "$ns_b"
ip link add vethSA type veth peer name vethSB
ip link set vethSA netns "$ns_a"; ip link set vethSB netns "$ns_b"
ip -n "$ns_a" addr add "$addr_a/24" dev vethSA
ip -n "$ns_b" addr add "$addr_b/24" dev vethSB
for ns in "$ns_a" "$ns_b"; do ip -n "$ns" link set lo up; done
ip -n "$ns_a" link set vethSA up; ip -n "$ns_b" link set vethSB up
ns_exec() {  # ns_exec NS CMD...: in network namespace NS with a private /dev/shm
  local ns=$1; shift
  ip netns exec "$ns" unshare --mount --propagation private \
    bash -c 'mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs /dev/shm && exec "$@"' ns-shm "$@"
}

canary=plaintext-canary-7f3a9c
scenario=$scratch/canary.yaml
scenario_variant "$source_dir/deploy/scenarios/default.yaml" "$scenario" "s['name'] = '$canary'"
pki=$scratch/pki
"$source_dir/deploy/pki.sh" --out "$pki" >/dev/null || fail "pki.sh failed"  # world and tool are enough

# secure_udp.xml for each side: its own veth address instead of 127.0.0.1, the peer's as
# initial peer; "plain" also without the security plugins.
make_profile() {  # make_profile SIDE MODE
  local dir=$scratch/profiles_$1_$2 own=$addr_a peer=$addr_b
  [[ $1 == b ]] && { own=$addr_b; peer=$addr_a; }
  mkdir -p "$dir"
  cp "$source_dir/deploy/profiles/topics_qos.xml" "$dir/"
  python3 - "$source_dir/deploy/profiles/secure_udp.xml" "$dir/profile.xml" "$own" "$peer" "$2" <<'PY'
import re, sys
src, dst, own, peer, mode = sys.argv[1:]
s = open(src).read()
peers = re.search(r"<initialPeersList>.*?</initialPeersList>", s, re.S)
assert peers and s.count("<address>127.0.0.1</address>") == 3, "secure_udp.xml changed shape"
s = s[:peers.start()] + peers.group(0).replace("127.0.0.1", peer) + s[peers.end():]
s = s.replace("<address>127.0.0.1</address>", f"<address>{own}</address>")
if mode == "plain":
    s, n = re.subn(r"<propertiesPolicy>.*?</propertiesPolicy>", "", s, flags=re.S)
    assert n == 1
open(dst, "w").write(s)
PY
  echo "$dir/profile.xml"
}

capture() {  # capture MODE: prints "<reader exit> <packets> <canary hits>"
  local mode=$1 pcap=$scratch/$1.pcap
  local profile_a profile_b
  profile_a=$(make_profile a "$mode"); profile_b=$(make_profile b "$mode")
  ip netns exec "$ns_a" timeout -k 2 60 tcpdump -i vethSA -U -w "$pcap" udp 2>"$scratch/tcpdump_$mode.err" &
  local dumper=$!
  for _ in $(seq 50); do grep -q "listening on" "$scratch/tcpdump_$mode.err" && break; sleep 0.1; done
  mkdir -p "$scratch/world_$mode"
  ns_exec "$ns_a" timeout -k 2 40 "$bin_dir/usv_world" --scenario "$scenario" --out "$scratch/world_$mode" \
    --dds-profile "$profile_a" --pki "$pki" --domain 97 >"$scratch/world_$mode.log" 2>&1 &
  local world=$!
  local status=0
  ns_exec "$ns_b" timeout -k 2 40 "$bin_dir/usv_topic" --dds-profile "$profile_b" --pki "$pki" --domain 97 \
    echo usv/obstacle_map --count 1 --timeout 30 >"$scratch/map_$mode.jsonl" 2>"$scratch/map_$mode.err" || status=$?
  sleep 1  # a second more of traffic (heartbeats, acknowledgments) into the capture
  kill -TERM "$world" 2>/dev/null || true; wait "$world" 2>/dev/null || true
  kill -INT "$dumper" 2>/dev/null || true; wait "$dumper" 2>/dev/null || true
  local packets hits
  packets=$(tcpdump -r "$pcap" 2>/dev/null | wc -l)
  hits=$(grep -c -a -F "$canary" "$pcap" || true)
  echo "$status $packets $hits"
}

read -r plain_status plain_packets plain_hits < <(capture plain)
((plain_status == 0)) || fail "plain: the reader in B got no map (exit $plain_status): $(tail -3 "$scratch/map_plain.err")"
grep -q "$canary" "$scratch/map_plain.jsonl" || fail "plain: the map read has no scenario name"
((plain_hits > 0)) || fail "plain: the scenario name is in none of $plain_packets captured packets (the capture sees nothing?)"

read -r secure_status secure_packets secure_hits < <(capture secure)
((secure_status == 0)) || fail "secure: the reader in B got no map (exit $secure_status): $(tail -3 "$scratch/map_secure.err")"
grep -q "$canary" "$scratch/map_secure.jsonl" || fail "secure: the map read has no scenario name"
((secure_packets > 20)) || fail "secure: only $secure_packets packets captured"
((secure_hits == 0)) || fail "secure: the scenario name is in clear in the capture ($secure_hits hit(s))"
# (Topic names do show: each participant presents its signed permissions document, which
# lists the topics it may use, in clear in the authentication handshake.)
for island in north_island west_island east_reef; do
  ! grep -q -a -F "$island" "$scratch/secure.pcap" || fail "secure: '$island' is in clear in the capture"
done
pass "over the veth: plain $plain_packets packets, scenario name in clear ($plain_hits hit(s)); secure $secure_packets packets, no scenario name or island name in clear, map delivered"
