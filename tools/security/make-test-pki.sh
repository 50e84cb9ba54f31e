#!/usr/bin/env bash
# make-test-pki.sh OUTDIR
#
# A TEST public-key infrastructure for DDS Security (OMG DDS Security 1.1,
# builtin plugins DDS:Auth:PKI-DH, DDS:Access:Permissions, DDS:Crypto:AES-GCM-GMAC
# as Cyclone DDS implements them), made with openssl only:
#
#   identity_ca.pem (+_key)      signs every participant's identity certificate
#   permissions_ca.pem (+_key)   signs governance.p7s and permissions.p7s
#   governance.xml / .p7s        domain 0-230: authenticated participants only,
#                                join access control, discovery, liveliness,
#                                RTPS messages and topic data ENCRYPTed
#   permissions.xml / .p7s       one grant per identity below, default DENY
#   <identity>/cert.pem key.pem  identities signed by the identity CA:
#     roadside-node              publishes roadside_* (the daemon)
#     traffic-centre             subscribes roadside_objects, roadside_diagnostics
#     denied-subscriber          valid identity, but roadside_* is denied to it
#   untrusted/                   a "traffic-centre" signed by a different CA that
#                                nobody trusts (for negative tests)
#   <identity>/security.xml      the Cyclone DDS <Security> element for it
#
# Every private key here is unencrypted and every CA key lies next to its
# certificate: for tests and trials only. A deployment keeps the CA keys
# offline and enrols each subscriber as docs/operations.md ("DDS Security") describes.
#
# Env: DAYS (validity of the identities and grants, default 365),
#      DOMAIN_MAX (highest domain id of the governance and grants, default 230).
set -euo pipefail
out=${1:?usage: make-test-pki.sh OUTDIR}
days=${DAYS:-365}
domain_max=${DOMAIN_MAX:-230}
command -v openssl >/dev/null || { echo "make-test-pki: openssl is not installed" >&2; exit 1; }
mkdir -p "$out"
out=$(cd "$out" && pwd)
umask 077
org="O=roadside-tracker test PKI"
# openssl chatters on stderr on success: show it only when a step fails.
quiet() { local log; log=$("$@" 2>&1) || { printf '%s\n' "$log" >&2; echo "make-test-pki: failed: $*" >&2; exit 1; }; }

# EC P-256 keys: one of the two key types the builtin PKI-DH plugin accepts
# (the other is RSA-2048), and quick to make.
newkey() { quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1"; }

ca() {  # ca NAME CN
  newkey "$out/$1_key.pem"
  quiet openssl req -x509 -new -key "$out/$1_key.pem" -out "$out/$1.pem" -days $((days * 10)) \
    -subj "/$org/CN=$2" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign"
}

identity() {  # identity DIR CN CA_NAME
  local dir="$out/$1"
  mkdir -p "$dir"
  newkey "$dir/key.pem"
  quiet openssl req -new -key "$dir/key.pem" -out "$dir/req.csr" -subj "/$org/CN=$2"
  quiet openssl x509 -req -in "$dir/req.csr" -CA "$out/$3.pem" -CAkey "$out/$3_key.pem" \
    -CAcreateserial -days "$days" -out "$dir/cert.pem"
  rm -f "$dir/req.csr"
}

# The subject as the permissions grant must spell it (RFC 2253: CN first).
subject() { openssl x509 -in "$1" -noout -subject -nameopt RFC2253 | sed 's/^subject=//'; }

ca identity_ca "roadside-tracker test identity CA"
ca permissions_ca "roadside-tracker test permissions CA"
identity roadside-node roadside-node identity_ca
identity traffic-centre traffic-centre identity_ca
identity denied-subscriber denied-subscriber identity_ca
# The impostor: same name as the permitted subscriber, its own CA.
mkdir -p "$out/untrusted"
ca untrusted/rogue_ca "rogue CA"
identity untrusted traffic-centre untrusted/rogue_ca
rm -f "$out"/*.srl "$out"/untrusted/*.srl

# --- governance -------------------------------------------------------------------
cat > "$out/governance.xml" <<XML
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>${domain_max}</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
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

# --- permissions ------------------------------------------------------------------
not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+${days} days" +%Y-%m-%dT%H:%M:%S)
domains="<domains><id_range><min>0</min><max>${domain_max}</max></id_range></domains>"
topics() { local t; printf '<topics>'; for t in "$@"; do printf '<topic>%s</topic>' "$t"; done; printf '</topics>'; }
grant() {  # grant NAME CERT RULES...
  local name=$1 cert=$2; shift 2
  cat <<XML
    <grant name="$name">
      <subject_name>$(subject "$cert")</subject_name>
      <validity><not_before>${not_before}</not_before><not_after>${not_after}</not_after></validity>
$(printf '      %s\n' "$@")
      <default>DENY</default>
    </grant>
XML
}
{
  cat <<XML
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
XML
  grant roadside-node "$out/roadside-node/cert.pem" \
    "<allow_rule>${domains}<publish>$(topics 'roadside_*')</publish></allow_rule>"
  grant traffic-centre "$out/traffic-centre/cert.pem" \
    "<allow_rule>${domains}<subscribe>$(topics roadside_objects roadside_diagnostics)</subscribe></allow_rule>"
  # It may join the domain (and use a sandbox topic), never the roadside topics.
  grant denied-subscriber "$out/denied-subscriber/cert.pem" \
    "<deny_rule>${domains}<publish>$(topics 'roadside_*')</publish><subscribe>$(topics 'roadside_*')</subscribe></deny_rule>" \
    "<allow_rule>${domains}<publish>$(topics 'sandbox_*')</publish><subscribe>$(topics 'sandbox_*')</subscribe></allow_rule>"
  cat <<XML
  </permissions>
</dds>
XML
} > "$out/permissions.xml"

# S/MIME signatures by the permissions CA, clear-text (-text) as the spec's
# builtin access control plugin reads them.
for doc in governance permissions; do
  quiet openssl smime -sign -text -in "$out/$doc.xml" -out "$out/$doc.p7s" \
    -signer "$out/permissions_ca.pem" -inkey "$out/permissions_ca_key.pem"
done

# --- Cyclone DDS configuration, one per identity -------------------------------------
# The <Security> element of //CycloneDDS/Domain. The plugin names resolve to
# Debian's /usr/lib/<triplet>/libddsc0debian/libdds_security_*.so.
security_xml() {  # security_xml DIR IDENTITY_CA
  cat > "$out/$1/security.xml" <<XML
<Security>
  <Authentication>
    <Library path="dds_security_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
    <IdentityCA>file:$2</IdentityCA>
    <IdentityCertificate>file:$out/$1/cert.pem</IdentityCertificate>
    <PrivateKey>file:$out/$1/key.pem</PrivateKey>
  </Authentication>
  <Cryptographic>
    <Library path="dds_security_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
  </Cryptographic>
  <AccessControl>
    <Library path="dds_security_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
    <PermissionsCA>file:$out/permissions_ca.pem</PermissionsCA>
    <Governance>file:$out/governance.p7s</Governance>
    <Permissions>file:$out/permissions.p7s</Permissions>
  </AccessControl>
</Security>
XML
}
for who in roadside-node traffic-centre denied-subscriber; do security_xml "$who" "$out/identity_ca.pem"; done
# The impostor trusts its own CA (it must, or its own participant fails).
security_xml untrusted "$out/untrusted/rogue_ca.pem"

chmod 0644 "$out"/*.pem "$out"/*.xml "$out"/*.p7s "$out"/*/cert.pem "$out"/*/security.xml "$out"/untrusted/rogue_ca.pem
chmod 0600 "$out"/*_key.pem "$out"/*/key.pem "$out"/untrusted/rogue_ca_key.pem
chmod 0755 "$out"/*/
echo "make-test-pki: test PKI in $out (valid ${days} days)"
