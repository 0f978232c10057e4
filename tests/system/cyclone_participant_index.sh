#!/usr/bin/env bash
# deploy/profiles/cyclone.xml lets a Cyclone participant join a host that already runs more
# than 10 participants (docs/cyclone.md): with ParticipantIndex auto, each participant
# takes the first free index (its port pair), and Cyclone's default MaxAutoParticipantIndex
# (9) leaves the 11th without one. Ten Cyclone readers take indices 0..9; an 11th with the
# shipped file minus MaxAutoParticipantIndex must fail with Cyclone's "Failed to find a free
# participant index", and one with the shipped file must start.
source "$(dirname "$0")/lib.sh"

reader=$bin_dir/usv_cyclone_reader
[[ -x "$reader" ]] || fail "usv_cyclone_reader not built (CycloneDDS missing? deploy/setup.sh installs it)"
shipped=$source_dir/deploy/profiles/cyclone.xml
grep -q '<MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>' "$shipped" || fail "$shipped does not set MaxAutoParticipantIndex 63"
default_index=$scratch/cyclone-default-index.xml
grep -v MaxAutoParticipantIndex "$shipped" >"$default_index"
domain=58

# start_reader NAME CONFIG: a reader in the background; its stdout on fd reader_fd[NAME].
declare -A reader_fd
start_reader() {
  local fd
  exec {fd}< <(exec "$reader" --out /dev/null --domain "$domain" --config "$2" --max-wall-s 120 2>"$scratch/$1.err")
  kill_at_exit "$!"
  reader_fd[$1]=$fd
}

for i in $(seq 0 9); do start_reader "r$i" "$shipped"; done
for i in $(seq 0 9); do
  read -r -t 60 -u "${reader_fd[r$i]}" line || fail "reader $i did not start: $(tail -2 "$scratch/r$i.err")"
  [[ "$line" == ready ]] || fail "reader $i said '$line'"
done

status=0
"$reader" --out /dev/null --domain "$domain" --config "$default_index" --max-wall-s 5 >"$scratch/default.out" 2>"$scratch/default.err" || status=$?
((status == 1)) || fail "the 11th participant with Cyclone's default index limit exited $status, expected 1: $(tail -2 "$scratch/default.err")"
grep -q "Failed to find a free participant index" "$scratch/default.err" ||
  fail "no 'Failed to find a free participant index' from Cyclone: $(tail -2 "$scratch/default.err")"

start_reader shipped "$shipped"
read -r -t 60 -u "${reader_fd[shipped]}" line || fail "the 11th participant with $shipped did not start: $(tail -2 "$scratch/shipped.err")"
[[ "$line" == ready ]] || fail "the 11th participant with $shipped said '$line'"
pass "10 participants running: the 11th fails with Cyclone's default MaxAutoParticipantIndex and starts with deploy/profiles/cyclone.xml"
