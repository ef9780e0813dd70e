#!/usr/bin/env bash
# Makes the DDS Security material of one gyrocosim deployment with openssl: a test CA, one
# identity per service, and the governance and permissions documents signed by the CA.
#   deploy/security/make-certs.sh OUT_DIR [--days N] [--force] [--rtps-protection KIND]
#       [--metadata-protection KIND] [--data-protection KIND] [--discovery-protection KIND]
#       [--liveliness-protection KIND]     KIND: NONE, SIGN or ENCRYPT
# OUT_DIR/
#   ca/ca.cert.pem          the CA certificate: identity CA and permissions CA (public)
#   ca/ca.key.pem           the CA's private key: keep it on the machine that makes the
#                           certificates, never on a service host
#   governance.xml/.p7s     the domain's rules (who may join, what is encrypted), signed
#   permissions.xml/.p7s    what each identity may publish and subscribe, signed
#   <service>/cert.pem      trajectory, plant, correction, logger: the service's identity
#   <service>/key.pem       (CN=gyrocosim-<service>) and its private key (mode 0600)
# A service host needs ca/ca.cert.pem, governance.p7s, permissions.p7s and its own
# <service>/ directory; deploy/launch/common.sh finds them under GYROCOSIM_SECURITY_DIR.
# Keys: ECDSA P-256 (what the builtin PKI-DH plugin supports besides RSA-2048, and faster).
# Validity: N days from now (default 365) for the certificates and the permission grants.
set -euo pipefail

usage() {
  echo "usage: $0 OUT_DIR [--days N] [--force] [--{rtps,metadata,data,discovery,liveliness}-protection NONE|SIGN|ENCRYPT]" >&2
  exit 2
}
die() { echo "make-certs.sh: $*" >&2; exit 1; }

# The protection kinds of the governance. The defaults are the cheapest that still give
# authentication of every participant, access control by topic, and confidentiality and
# integrity of every data and status sample (data ENCRYPT: AES-GCM, which authenticates
# too); what each costs: README.md, "Security" (deploy/bench/security.sh measures it).
declare -A protection=([rtps]=NONE [metadata]=NONE [data]=ENCRYPT [discovery]=ENCRYPT [liveliness]=ENCRYPT)
out="" days=365 force=0
while [ $# -gt 0 ]; do
  case "$1" in
    --days) [ $# -ge 2 ] || usage; days="$2"; shift 2 ;;
    --rtps-protection|--metadata-protection|--data-protection|--discovery-protection|--liveliness-protection)
      [ $# -ge 2 ] || usage
      [[ "$2" =~ ^(NONE|SIGN|ENCRYPT)$ ]] || die "$1 $2: expected NONE, SIGN or ENCRYPT"
      kind="${1#--}"; protection[${kind%-protection}]="$2"; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) usage ;;
    -*) echo "make-certs.sh: unknown option $1" >&2; usage ;;
    *) [ -z "$out" ] || usage; out="$1"; shift ;;
  esac
done
[ -n "$out" ] || usage
[[ "$days" =~ ^[0-9]+$ ]] && [ "$days" -ge 1 ] && [ "$days" -le 36500 ] ||
  die "--days $days: expected an integer in [1, 36500]"
command -v openssl > /dev/null || die "openssl not found (Debian: apt-get install openssl)"
if [ -e "$out/ca/ca.key.pem" ] && [ "$force" = 0 ]; then
  die "$out already holds a CA: refusing to replace it (--force replaces everything)"
fi
mkdir -p "$out"
out="$(cd "$out" && pwd)"
source "$(dirname "${BASH_SOURCE[0]}")/../launch/roles.sh"
services=("${GYROCOSIM_ROLES[@]}")
# What each role publishes and subscribes (follows services/*/main.cpp); every service
# publishes and reads the status topic (start-up handshake, the logger's progress, end of
# run, faults).
declare -A publishes=([trajectory]="vehicle instruments status" [plant]="measurements records status"
                      [correction]="torques status" [logger]="status")
declare -A subscribes=([trajectory]="status" [plant]="vehicle torques status"
                       [correction]="instruments measurements status" [logger]="records status")
for s in "${services[@]}"; do
  [ -n "${publishes[$s]:-}" ] || die "role $s (deploy/launch/roles.sh) has no grant here: add its topics"
done
domains='<domains><id_range><min>0</min><max>232</max></id_range></domains>'
umask 077

# The CA: self-signed, P-256; it signs the certificates and (digitalSignature) the
# governance and permissions documents.
mkdir -p "$out/ca"
openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/ca.key.pem"
openssl req -x509 -new -sha256 -key "$out/ca/ca.key.pem" -days "$days" -subj "/CN=gyrocosim test CA" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
  -out "$out/ca/ca.cert.pem"

# One identity per service, signed by the CA. The subject is a single CN, so that the
# permissions' subject_name (RFC 2253) has one spelling only.
identity() {
  local name="$1" dir="$out/$1"
  mkdir -p "$dir"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  openssl req -new -sha256 -key "$dir/key.pem" -subj "/CN=gyrocosim-$name" -out "$dir/cert.csr"
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$dir/ext.cnf"
  openssl x509 -req -sha256 -in "$dir/cert.csr" -CA "$out/ca/ca.cert.pem" -CAkey "$out/ca/ca.key.pem" \
    -CAcreateserial -days "$days" -extfile "$dir/ext.cnf" -out "$dir/cert.pem" 2> /dev/null
  rm -f "$dir/cert.csr" "$dir/ext.cnf"
  openssl verify -CAfile "$out/ca/ca.cert.pem" "$dir/cert.pem" > /dev/null ||
    die "the certificate of $name does not verify against the CA"
}
for s in "${services[@]}"; do identity "$s"; done
rm -f "$out/ca/ca.cert.srl"

# Governance: nobody joins without a certificate of this CA and a signed grant (join
# access control); every topic (also any other one) is under read and write access
# control, so what the permissions do not allow is refused; the protection kinds above
# (by default every sample's payload encrypted with AES-GCM, the discovery of endpoints
# and the liveliness messages too; the RTPS messages and submessage headers not).
enabled() { [ "$1" = NONE ] && echo false || echo true; }
topic_rule() {
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>$(enabled "${protection[discovery]}")</enable_discovery_protection>
          <enable_liveliness_protection>$(enabled "${protection[liveliness]}")</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>${protection[metadata]}</metadata_protection_kind>
          <data_protection_kind>${protection[data]}</data_protection_kind>
        </topic_rule>
EOF
}
cat > "$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>${protection[discovery]}</discovery_protection_kind>
      <liveliness_protection_kind>${protection[liveliness]}</liveliness_protection_kind>
      <rtps_protection_kind>${protection[rtps]}</rtps_protection_kind>
      <topic_access_rules>
$(topic_rule 'gyrocosim/*')
$(topic_rule '*')
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF

# Permissions: one grant per identity (publishes, subscribes above), default DENY.
# Every endpoint lives in the partition of its run (services/dds/participant.hpp); each
# service's writers also in gyrocosim.from.<its role>, which only its own grant allows:
# in secure mode a Status speaks for a role only from a writer in that role's partition
# (services/dds/include/gyrocosim/dds/session.hpp, "identity").
topics() { local t; for t in "$@"; do printf '<topic>gyrocosim/%s</topic>' "$t"; done; }
partitions='<partitions><partition>gyrocosim.run.*</partition></partitions>'
from_partitions() {
  printf '<partitions><partition>gyrocosim.run.*</partition><partition>gyrocosim.from.%s</partition></partitions>' "$1"
}

grant() {
  local name="$1" publish="$2" subscribe="$3"
  # shellcheck disable=SC2086 # word splitting of the topic lists is intended
  cat <<EOF
    <grant name="gyrocosim-$name">
      <subject_name>CN=gyrocosim-$name</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        $domains
        <publish><topics>$(topics $publish)</topics>$(from_partitions "$name")</publish>
        <subscribe><topics>$(topics $subscribe)</topics>$partitions</subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
}
not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
cat > "$out/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
$(for s in "${services[@]}"; do grant "$s" "${publishes[$s]}" "${subscribes[$s]}"; done)
  </permissions>
</dds>
EOF

# S/MIME signatures by the CA (what the Access-Permissions plugin verifies).
for doc in governance permissions; do
  openssl smime -sign -text -in "$out/$doc.xml" -out "$out/$doc.p7s" \
    -signer "$out/ca/ca.cert.pem" -inkey "$out/ca/ca.key.pem"
  openssl smime -verify -text -in "$out/$doc.p7s" -CAfile "$out/ca/ca.cert.pem" > /dev/null 2>&1 ||
    die "the signature of $doc.p7s does not verify"
done

# Public files readable by the service accounts; private keys stay 0600.
chmod 0755 "$out" "$out/ca" "${services[@]/#/$out/}"
chmod 0644 "$out/ca/ca.cert.pem" "$out"/*.xml "$out"/*.p7s "$out"/*/cert.pem
echo "make-certs.sh: CA, identities (${services[*]}), governance (protection: rtps ${protection[rtps]}," \
     "metadata ${protection[metadata]}, data ${protection[data]}, discovery ${protection[discovery]}," \
     "liveliness ${protection[liveliness]}) and permissions in $out"
