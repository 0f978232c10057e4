#!/usr/bin/env bash
# pki.sh --out DIR --scenario FILE [...]: the DDS-Security PKI of a fleet (docs/security.md).
set -euo pipefail

usage() {
  cat <<USAGE
usage: deploy/pki.sh --out DIR [--scenario FILE] [--identity NAME]... [--revoke NAME] [--days N]

Makes (with openssl, ECDSA prime256v1) the DDS-Security PKI that deploy/profiles/secure.xml
needs, in DIR:
  identity_ca.pem/.key       the CA that signs every identity certificate
  permissions_ca.pem/.key    the CA that signs the governance and permissions documents
  governance.xml/.p7s        discovery, liveliness and every topic's data signed and
                             encrypted; unauthenticated participants refused; join access control
  identities/NAME/           key.pem (0600), cert.pem (CN=NAME), permissions.xml/.p7s
One identity per role: world, coordinator, standby-coordinator, recorder, tool (usv_topic,
read-only), and agent-N and bridge-N for every vessel id N of --scenario. Each may publish
only what its role writes and subscribe only what it reads (docs/topics.md); agent-N and
bridge-N may publish commands only in partition vessel_N (vessel N's).

Idempotent: a second run adds the identities that are missing and keeps every existing key,
certificate and CA (a CA is never overwritten). Re-running with another scenario adds its
new boats.

  --out DIR        the PKI folder (created if missing)
  --scenario FILE  scenario YAML: an agent and a bridge identity per vessel id
  --identity NAME  also make this identity (a role name above, or agent-N / bridge-N)
  --revoke NAME    re-issue NAME's permissions as denied (it can no longer join the domain);
                   nothing else is touched. Give its processes the new file (re-run the
                   copy to the boat); docs/security.md says what a revocation does not cover
  --days N         validity of new certificates and grants (default 3650)
  --help           this text
Exit codes: 0 done, 1 openssl failed, 2 bad input.
USAGE
}

die() { echo "pki.sh: $*" >&2; exit 2; }
out=""; scenario=""; revoke=""; days=3650; extra=()
while (($#)); do
  case "$1" in
    --help|-h) usage; exit 0 ;;
    --out) out=${2:?--out needs a folder}; shift 2 ;;
    --out=*) out=${1#*=}; shift ;;
    --scenario) scenario=${2:?--scenario needs a file}; shift 2 ;;
    --scenario=*) scenario=${1#*=}; shift ;;
    --identity) extra+=("${2:?--identity needs a name}"); shift 2 ;;
    --identity=*) extra+=("${1#*=}"); shift ;;
    --revoke) revoke=${2:?--revoke needs an identity name}; shift 2 ;;
    --revoke=*) revoke=${1#*=}; shift ;;
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --days=*) days=${1#*=}; shift ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -n "$out" ]] || die "--out DIR is required (see --help)"
[[ "$days" =~ ^[0-9]+$ && "$days" -ge 1 && "$days" -le 36500 ]] || die "--days must be 1..36500, got '$days'"
command -v openssl >/dev/null || { echo "pki.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }

valid_name() { [[ "$1" =~ ^(world|coordinator|standby-coordinator|recorder|tool|agent-[0-9]+|bridge-[0-9]+)$ ]]; }

names=(world coordinator standby-coordinator recorder tool)
if [[ -n "$scenario" ]]; then
  [[ -f "$scenario" ]] || die "scenario file '$scenario' not found"
  ids=$(python3 - "$scenario" <<'PY'
import sys, yaml
try:
    s = yaml.safe_load(open(sys.argv[1]))
    ids = [v["id"] for v in s["vessels"]]
except Exception as e:
    sys.exit(f"{sys.argv[1]}: cannot read vessels[].id ({e})")
for i in ids:
    if not isinstance(i, int) or not 1 <= i <= 65535:
        sys.exit(f"{sys.argv[1]}: vessels[].id {i!r} is not an integer in 1..65535")
print(" ".join(str(i) for i in ids))
PY
) || die "$ids"
  for id in $ids; do names+=("agent-$id" "bridge-$id"); done
fi
for n in "${extra[@]}"; do valid_name "$n" || die "--identity '$n': expected world, coordinator, standby-coordinator, recorder, tool, agent-N or bridge-N"; names+=("$n"); done
if [[ -n "$revoke" ]]; then valid_name "$revoke" || die "--revoke '$revoke' is not an identity name"; fi

mkdir -p "$out/identities"
out=$(cd "$out" && pwd)
# Runs in parallel (experiment.sh --jobs) may complete the same PKI at once: one at a time.
exec 9>"$out/.lock"
flock 9
umask 077
ossl() { openssl "$@" 2>"$out/.openssl.err" || { echo "pki.sh: openssl $1 failed: $(cat "$out/.openssl.err")" >&2; exit 1; }; }

# --- the two CAs: made once, never overwritten ------------------------------------------
make_ca() {  # make_ca FILE_STEM COMMON_NAME
  local stem=$out/$1
  if [[ -e "$stem.pem" || -e "$stem.key" ]]; then
    [[ -f "$stem.pem" && -f "$stem.key" ]] || die "$stem.pem / $stem.key: only one of the pair exists; refusing to make a new CA over it"
    return 0
  fi
  ossl ecparam -name prime256v1 -genkey -noout -out "$stem.key"
  ossl req -new -x509 -sha256 -key "$stem.key" -out "$stem.pem" -days "$days" -subj "/O=usv-hunt/CN=$2"
  chmod 600 "$stem.key"; chmod 644 "$stem.pem"
  echo "pki.sh: made $1 ($2)"
}
make_ca identity_ca "usv-hunt identity CA"
make_ca permissions_ca "usv-hunt permissions CA"

sign() {  # sign XML P7S: S/MIME, signed by the permissions CA (what Fast DDS verifies)
  ossl smime -sign -in "$1" -text -out "$2.tmp" -signer "$out/permissions_ca.pem" -inkey "$out/permissions_ca.key"
  chmod 644 "$2.tmp"; mv "$2.tmp" "$2"
}

# --- governance -------------------------------------------------------------------------
# rtps_protection_kind NONE: every submessage (metadata) and payload (data) of every topic
# and of discovery and liveliness is still encrypted, but not the RTPS message as a whole
# again. Measured: with ENCRYPT, Fast DDS 2.9.1 (built with statistics, as Debian's is)
# aborts in add_statistics_submessage ("msg->max_size >= msg->length +
# statistics_submessage_length") once a message fills its buffer: the world died at tick
# 315 of the default hunt. docs/security.md.
if [[ ! -f "$out/governance.p7s" ]]; then
  cat >"$out/governance.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
  chmod 644 "$out/governance.xml"
  sign "$out/governance.xml" "$out/governance.p7s"
  echo "pki.sh: made governance.p7s"
fi

# --- permissions: least privilege, from docs/topics.md section 3 ------------------------
topics() { local t; for t in "$@"; do printf '<topic>usv/%s</topic>' "$t"; done; }
rule() {  # rule publish|subscribe PARTITION_OR_EMPTY TOPIC...
  local kind=$1 partition=$2; shift 2
  local parts=""
  [[ -n "$partition" ]] && parts="<partitions><partition>$partition</partition></partitions>"
  printf '      <allow_rule>\n        <domains><id_range><min>0</min><max>232</max></id_range></domains>\n'
  printf '        <%s><topics>%s</topics>%s</%s>\n      </allow_rule>\n' "$kind" "$(topics "$@")" "$parts" "$kind"
}
# Fast DDS 2.9 decides a topic by the first allow_rule listing it, and checks the
# endpoint's partitions against that rule only: the command rules come first, each alone.
rules_of() {  # rules_of NAME: the allow rules of that role
  local name=$1 states="vessel_state target_state fleet_state run_status"
  case "$name" in
    world)
      rule subscribe "vessel_*" vessel_command
      rule publish "" vessel_state target_state fleet_state run_status obstacle_map
      rule subscribe "" hunt_status vessel_report ;;
    coordinator|standby-coordinator)
      rule publish "" fleet_assignment assignment hunt_status
      rule subscribe "" fleet_state obstacle_map run_status hunt_status ;;
    recorder)
      rule subscribe "vessel_*" vessel_command
      rule subscribe "" $states obstacle_map planned_path fleet_assignment assignment hunt_status vessel_report ;;
    tool)
      rule subscribe "vessel_*" vessel_command
      rule subscribe "" $states obstacle_map planned_path fleet_assignment assignment hunt_status vessel_report ;;
    agent-*)
      rule publish "vessel_${name#agent-}" vessel_command
      rule publish "" planned_path
      rule subscribe "" fleet_state fleet_assignment obstacle_map run_status ;;
    bridge-*)
      rule publish "vessel_${name#bridge-}" vessel_command
      rule publish "" vessel_report
      rule subscribe "" $states obstacle_map fleet_assignment assignment ;;
  esac
}
write_permissions() {  # write_permissions NAME allow|deny
  local name=$1 mode=$2 dir=$out/identities/$1
  local not_before not_after body
  not_before=$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')
  not_after=$(date -u +%Y-%m-%dT%H:%M:%S -d "+$days days")
  if [[ $mode == allow ]]; then
    body=$(rules_of "$name")
  else
    body=$(printf '      <deny_rule>\n        <domains><id_range><min>0</min><max>232</max></id_range></domains>\n        <publish><topics><topic>*</topic></topics></publish>\n        <subscribe><topics><topic>*</topic></topics></subscribe>\n      </deny_rule>')
  fi
  cat >"$dir/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- Permissions of identity $name ($mode), made by deploy/pki.sh on $(date -u +%Y-%m-%dT%H:%M:%SZ) -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
$body
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  chmod 644 "$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
}

made=0
for name in "${names[@]}"; do
  dir=$out/identities/$name
  [[ -f "$dir/cert.pem" && -f "$dir/key.pem" && -f "$dir/permissions.p7s" ]] && continue
  mkdir -p "$dir"
  if [[ ! -f "$dir/key.pem" ]]; then
    ossl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
    chmod 600 "$dir/key.pem"
  fi
  if [[ ! -f "$dir/cert.pem" ]]; then
    ossl req -new -sha256 -key "$dir/key.pem" -subj "/CN=$name" -out "$dir/cert.csr"
    ossl x509 -req -sha256 -in "$dir/cert.csr" -CA "$out/identity_ca.pem" -CAkey "$out/identity_ca.key" \
      -set_serial "0x$(openssl rand -hex 8)" -days "$days" -out "$dir/cert.pem"
    rm -f "$dir/cert.csr"; chmod 644 "$dir/cert.pem"
  fi
  [[ -f "$dir/permissions.p7s" ]] || write_permissions "$name" allow
  made=$((made + 1))
done

if [[ -n "$revoke" ]]; then
  [[ -d "$out/identities/$revoke" ]] || die "--revoke $revoke: no such identity in $out/identities"
  write_permissions "$revoke" deny
  echo "pki.sh: revoked $revoke (permissions re-issued as denied)"
fi
rm -f "$out/.openssl.err"
echo "pki.sh: $out: ${#names[@]} identities wanted, $made made, the others kept"
