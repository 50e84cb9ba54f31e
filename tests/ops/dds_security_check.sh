#!/usr/bin/env bash
# dds_security_check.sh [PROBE [DAEMON ECHO]]
#
# 1. tools/security/make-test-pki.sh makes a test PKI; the signed governance and
#    permissions verify against the permissions CA (openssl smime -verify) and
#    hold the documents as written; the identities verify against the identity
#    CA, the impostor's does not.
# 2. With PROBE (tests/ops/secure_probe.cpp), over loopback in a private domain:
#    the node publishes roadside_objects with Cyclone's builtin security
#    plugins (configured by participant QoS properties; the subscribers by the
#    <Security> XML make-test-pki.sh writes); the permitted traffic-centre receives it; the impostor (untrusted
#    CA) receives nothing; the denied subscriber is refused the topic; and the
#    sample's key never appears in clear in what the node sends (it does without
#    security: the control run).
# 3. With DAEMON and ECHO: the real daemon, its dds.security.* keys set to the
#    node's files, serves roadside-echo configured as the traffic centre, and
#    neither the impostor nor a subscriber without security gets anything.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
probe=${1:-}
daemon=${2:-}
echo_tool=${3:-}
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
status=0
fail() { echo "FAIL: $*"; status=1; }

pki=$tmp/pki
"$root/tools/security/make-test-pki.sh" "$pki"
for doc in governance permissions; do
  if openssl smime -verify -text -in "$pki/$doc.p7s" -CAfile "$pki/permissions_ca.pem" -out "$tmp/$doc.out" 2>"$tmp/err"; then
    if diff -q <(tr -d '\r' < "$tmp/$doc.out") "$pki/$doc.xml" >/dev/null; then
      echo "$doc.p7s: signature verified, content is $doc.xml"
    else
      fail "$doc.p7s does not hold $doc.xml"
    fi
  else
    fail "$doc.p7s does not verify: $(cat "$tmp/err")"
  fi
  # Signed by anyone else, it must not verify.
  if openssl smime -verify -text -in "$pki/$doc.p7s" -CAfile "$pki/identity_ca.pem" -out /dev/null 2>/dev/null; then
    fail "$doc.p7s verifies against the identity CA too"
  fi
done
grep -q '<data_protection_kind>ENCRYPT</data_protection_kind>' "$pki/governance.xml" || fail "data not ENCRYPTed"
grep -q '<rtps_protection_kind>ENCRYPT</rtps_protection_kind>' "$pki/governance.xml" || fail "RTPS not ENCRYPTed"
for who in roadside-node traffic-centre denied-subscriber; do
  openssl verify -CAfile "$pki/identity_ca.pem" "$pki/$who/cert.pem" >/dev/null || fail "$who's certificate"
  subject=$(openssl x509 -in "$pki/$who/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  grep -qF "<subject_name>$subject</subject_name>" "$pki/permissions.xml" || fail "no grant for $subject"
done
if openssl verify -CAfile "$pki/identity_ca.pem" "$pki/untrusted/cert.pem" >/dev/null 2>&1; then
  fail "the impostor's certificate verifies against the identity CA"
fi
[ "$(stat -c %a "$pki/roadside-node/key.pem")" = 600 ] || fail "private key is not 0600"
echo "PKI: identities and grants consistent"

if [ -z "$probe" ] || [ ! -x "$probe" ]; then
  echo "SKIP: no secure_probe binary (rt_idl not built): the PKI checks passed, the DDS run did not happen"
  exit $(( status == 0 ? 77 : 1 ))
fi
command -v strace >/dev/null || { echo "SKIP: strace missing (tools/install-deps.sh)"; exit 77; }

# A domain of our own so other tests on this machine do not interfere.
export RT_DDS_DOMAIN=$(( 100 + $$ % 100 ))
uri() {  # uri IDENTITY|none
  local security=""
  [ "$1" != none ] && security=$(cat "$pki/$1/security.xml")
  echo "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces></General>${security}</Domain></CycloneDDS>"
}
marker="roadside-marker-$$"
hex=$(printf '%s' "$marker" | od -An -tx1 | tr -d ' \n' | sed 's/../\\\\x&/g')
run() {  # run NAME IDENTITY ROLE SECONDS [strace]
  local name=$1 who=$2 role=$3 secs=$4
  if [ "${5:-}" = strace ] && [ "$who" = roadside-node ]; then
    # The node takes its security from participant QoS properties (the route
    # the daemon's dds.security.* keys map to), with no <Security> in its XML:
    # the subscribers use the XML route, so this also shows the two agree.
    RT_SEC_IDENTITY_CA=$pki/identity_ca.pem RT_SEC_IDENTITY_CERTIFICATE=$pki/$who/cert.pem \
    RT_SEC_IDENTITY_KEY=$pki/$who/key.pem RT_SEC_PERMISSIONS_CA=$pki/permissions_ca.pem \
    RT_SEC_GOVERNANCE=$pki/governance.p7s RT_SEC_PERMISSIONS=$pki/permissions.p7s \
    CYCLONEDDS_URI=$(uri none) strace -f -qq -e trace=sendto,sendmsg -s 65536 -xx -o "$tmp/$name.trace" \
      "$probe" "$role" "$secs" "$marker" > "$tmp/$name.out" 2> "$tmp/$name.err" &
  elif [ "${5:-}" = strace ]; then
    CYCLONEDDS_URI=$(uri "$who") strace -f -qq -e trace=sendto,sendmsg -s 65536 -xx -o "$tmp/$name.trace" \
      "$probe" "$role" "$secs" "$marker" > "$tmp/$name.out" 2> "$tmp/$name.err" &
  else
    CYCLONEDDS_URI=$(uri "$who") "$probe" "$role" "$secs" "$marker" > "$tmp/$name.out" 2> "$tmp/$name.err" &
  fi
  pids+=($!)
}
result() { sed -n 's/^result: //p' "$tmp/$1.out"; }

echo "== secured: node publishes; traffic-centre, impostor and denied subscriber listen (domain $RT_DDS_DOMAIN)"
run node roadside-node pub 7 strace
sleep 0.3
run permitted traffic-centre sub 6
run impostor untrusted sub 6
run denied denied-subscriber sub 6
wait "${pids[@]}" || true
pids=()
echo "  node:      $(result node)"
echo "  permitted: $(result permitted)"
echo "  impostor:  $(result impostor)"
echo "  denied:    $(result denied)"
received=$(result permitted | sed -n 's/^received \([0-9]*\)$/\1/p')
[ -n "$received" ] && [ "$received" -gt 0 ] || { fail "the permitted subscriber received nothing"; tail -5 "$tmp/permitted.err"; }
[ "$(result impostor)" = "received 0" ] || fail "the impostor: '$(result impostor)' (expected received 0)"
case "$(result denied)" in
  *"refused: Not Allowed By Security") ;;
  *) fail "the denied subscriber: '$(result denied)' (expected a refusal by security)";;
esac
grep -q 'handshake.*failed\|Certificate not valid' "$tmp/impostor.err" "$tmp/node.err" "$tmp/permitted.err" \
  || fail "no failed handshake logged for the impostor"
if grep -q "$hex" "$tmp/node.trace"; then
  fail "the sample's key is readable in the node's packets (not encrypted)"
else
  echo "  the key '$marker' does not appear in the node's $(grep -c 'send' "$tmp/node.trace") sends"
fi

echo "== control: the same without security (the check must see the key in clear)"
run plain none pub 3 strace
sleep 0.3
run plainsub none sub 2.5
wait "${pids[@]}" || true
pids=()
echo "  node: $(result plain); subscriber: $(result plainsub)"
grep -q "$hex" "$tmp/plain.trace" || fail "the control run's packets do not show the key: the encryption check cannot fail"

if [ -z "$daemon" ] || [ ! -x "$daemon" ] || [ -z "$echo_tool" ] || [ ! -x "$echo_tool" ]; then
  echo "SKIP: the daemon or roadside-echo is not built: the PKI and probe checks ran, the daemon's secured run did not"
  exit $(( status == 0 ? 77 : 1 ))
fi
echo "== the daemon with dds.security.* (node identity); roadside-echo as traffic centre, impostor, unsecured"
domain=$((RT_DDS_DOMAIN + 1))
security_yaml() {  # security_yaml IDENTITY IDENTITY_CA
  cat <<YAML
dds:
  domain_id: $domain
  security:
    identity_ca: $2
    identity_certificate: $pki/$1/cert.pem
    identity_key: $pki/$1/key.pem
    permissions_ca: $pki/permissions_ca.pem
    governance: $pki/governance.p7s
    permissions: $pki/permissions.p7s
YAML
}
security_yaml roadside-node "$pki/identity_ca.pem" > "$tmp/node.yaml"
security_yaml traffic-centre "$pki/identity_ca.pem" > "$tmp/tc.yaml"
security_yaml untrusted "$pki/untrusted/rogue_ca.pem" > "$tmp/impostor.yaml"
printf 'dds:\n  domain_id: %s\n' "$domain" > "$tmp/plain.yaml"
# Every other key takes its default (the built-in simulated intersection).
export CYCLONEDDS_URI=$(uri none)
"$daemon" --config "$tmp/node.yaml" --set node.id="$marker" > "$tmp/daemon.out" 2>&1 &
dpid=$!
pids+=($dpid)
# Each subscriber must end by itself with exit 0: after 5 lists, or after its
# 8 s with nothing. One that dies at start (a bad config, a participant that
# cannot be made) would otherwise count as "got nothing".
declare -A epid erc
for who in tc impostor plain; do
  "$echo_tool" --config "$tmp/$who.yaml" --json -n 5 --timeout 8 > "$tmp/echo-$who.out" 2> "$tmp/echo-$who.err" &
  epid[$who]=$!
  pids+=($!)
done
for who in tc impostor plain; do
  set +e; wait "${epid[$who]}"; erc[$who]=$?; set -e
done
kill -TERM "$dpid" 2>/dev/null || true
set +e; wait "$dpid"; drc=$?; set -e
pids=()
tc=$(grep -c "\"sensor_id\":\"$marker\"" "$tmp/echo-tc.out" || true)
imp=$(grep -c . "$tmp/echo-impostor.out" || true)
pl=$(grep -c . "$tmp/echo-plain.out" || true)
echo "  traffic centre: $tc object lists; impostor: $imp lines; unsecured: $pl lines; daemon exit $drc"
[ "$tc" -ge 5 ] || { fail "the traffic centre got $tc object lists from the secured daemon"; tail -5 "$tmp/daemon.out" "$tmp/echo-tc.err"; }
[ "$imp" -eq 0 ] || fail "the impostor got data from the secured daemon"
[ "$pl" -eq 0 ] || fail "an unsecured subscriber got data from the secured daemon"
[ "$drc" -eq 0 ] || { fail "the secured daemon exited $drc"; tail -5 "$tmp/daemon.out"; }
for who in tc impostor plain; do
  [ "${erc[$who]}" -eq 0 ] || { fail "roadside-echo ($who) exited ${erc[$who]}"; tail -5 "$tmp/echo-$who.err"; }
done
exit $status
