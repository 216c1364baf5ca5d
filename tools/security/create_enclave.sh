#!/usr/bin/env bash
# Adds one enclave (one DDS-Security identity and its permissions) to a
# keystore made by create_keystore.sh, laid out as ROS 2's SROS2 does
# (`ros2 security create_enclave`), so rmw_fastrtps / rmw_cyclonedds load it too:
#   KEYSTORE/enclaves/<ENCLAVE>/cert.pem              identity, CN=<ENCLAVE>, signed by the identity CA
#                              key.pem               its private key (ECDSA P-256)
#                              identity_ca.cert.pem  -> ../../public/identity_ca.cert.pem
#                              permissions_ca.cert.pem -> ../../public/permissions_ca.cert.pem
#                              governance.p7s        -> ../governance.p7s
#                              permissions.xml       DDS-Security permissions (grant for CN=<ENCLAVE>)
#                              permissions.p7s       the same, S/MIME-signed by the permissions CA
#
#   tools/security/create_enclave.sh KEYSTORE ENCLAVE [--publish "TOPIC..."] [--subscribe "TOPIC..."]
#                                    [--days N] [--expired]
# TOPICs are ROS names (/imu0); the permissions name the DDS topics (rt/imu0),
# as SROS2's templates do. Everything not granted is denied. Domains 0..232.
# --expired: a certificate that expired yesterday (for the refusal test).
set -euo pipefail

usage() { echo "usage: $0 KEYSTORE ENCLAVE [--publish \"T...\"] [--subscribe \"T...\"] [--days N] [--expired]" >&2; exit 2; }
[ $# -ge 2 ] || usage
KS=$1 ENCLAVE=$2
shift 2
PUB="" SUB="" DAYS=3650 EXPIRED=0
while [ $# -gt 0 ]; do
  case "$1" in
    --publish) PUB=$2; shift 2 ;;
    --subscribe) SUB=$2; shift 2 ;;
    --days) DAYS=$2; shift 2 ;;
    --expired) EXPIRED=1; shift ;;
    *) usage ;;
  esac
done
case "$ENCLAVE" in /*) ;; *) echo "$0: enclave must start with '/': $ENCLAVE" >&2; exit 2 ;; esac
for f in public/identity_ca.cert.pem private/identity_ca.key.pem public/permissions_ca.cert.pem \
         private/permissions_ca.key.pem enclaves/governance.p7s; do
  [ -e "$KS/$f" ] || { echo "$0: $KS is not a keystore (no $f; run create_keystore.sh)" >&2; exit 1; }
done

DIR="$KS/enclaves${ENCLAVE}"
mkdir -p "$DIR"
rel=$(realpath --relative-to="$DIR" "$KS")
ln -sfn "$rel/public/identity_ca.cert.pem" "$DIR/identity_ca.cert.pem"
ln -sfn "$rel/public/permissions_ca.cert.pem" "$DIR/permissions_ca.cert.pem"
ln -sfn "$(realpath --relative-to="$DIR" "$KS/enclaves")/governance.p7s" "$DIR/governance.p7s"

# Identity: CN is the enclave path ('/' escaped for -subj).
openssl ecparam -name prime256v1 -genkey -noout -out "$DIR/key.pem"
chmod 600 "$DIR/key.pem"
subj="/CN=${ENCLAVE//\//\\/}"
openssl req -new -key "$DIR/key.pem" -subj "$subj" -out "$DIR/cert.csr"
days=$DAYS
[ $EXPIRED -eq 1 ] && days=-1
openssl x509 -req -in "$DIR/cert.csr" -CA "$KS/public/identity_ca.cert.pem" -CAkey "$KS/private/identity_ca.key.pem" \
  -CAcreateserial -CAserial "$KS/private/serial" -days "$days" -sha256 -out "$DIR/cert.pem" 2>/dev/null
rm -f "$DIR/cert.csr"

topics() {
  for t in $1; do
    t=${t#/}
    echo "            <topic>rt/$t</topic>"
  done
}
not_before=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)  # slack for clock skew between hosts
not_after=$(date -u -d "+${DAYS} days" +%Y-%m-%dT%H:%M:%S)
{
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${ENCLAVE}">
      <subject_name>CN=${ENCLAVE}</subject_name>
      <validity>
        <not_before>${not_before}</not_before>
        <not_after>${not_after}</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>232</max></id_range>
        </domains>
XML
  if [ -n "$PUB" ]; then
    printf '        <publish>\n          <topics>\n%s\n          </topics>\n        </publish>\n' "$(topics "$PUB")"
  fi
  if [ -n "$SUB" ]; then
    printf '        <subscribe>\n          <topics>\n%s\n          </topics>\n        </subscribe>\n' "$(topics "$SUB")"
  fi
  cat <<XML
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
} > "$DIR/permissions.xml"
openssl smime -sign -text -in "$DIR/permissions.xml" -out "$DIR/permissions.p7s" \
  -signer "$KS/public/permissions_ca.cert.pem" -inkey "$KS/private/permissions_ca.key.pem"
echo "create_enclave: $DIR"
