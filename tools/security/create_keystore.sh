#!/usr/bin/env bash
# Makes a DDS-Security keystore for the lmsckf graph, laid out as ROS 2's SROS2
# does (`ros2 security create_keystore` + one `create_enclave` per node):
#   KEYSTORE/public/ca.cert.pem              the test CA (self-signed, ECDSA P-256)
#            public/identity_ca.cert.pem     -> ca.cert.pem (one CA for both roles, as SROS2)
#            public/permissions_ca.cert.pem  -> ca.cert.pem
#            private/ca.key.pem (+ identity_ca.key.pem, permissions_ca.key.pem -> ca.key.pem)
#            enclaves/governance.xml, governance.p7s (signed by the permissions CA)
#            enclaves/lmsckf/<component>/...  one enclave per component (create_enclave.sh)
# A ROS 2 node with an enclave made from the same CA (ros2 security create_enclave
# KEYSTORE /my/node) can join; its permissions must name the topics it uses.
#
#   tools/security/create_keystore.sh KEYSTORE [--days N] [--protection data|full]
#
# Governance: no unauthenticated participants, join access control, discovery
# and liveliness encrypted, every topic with read/write access control and
# encrypted (AES-GCM: authenticated) data. --protection full (SROS2's default
# document) also encrypts every submessage (metadata) and signs every RTPS
# message: three cryptographic passes over each image instead of one
# (docs/dds.md, "Secure graph": measured cost); default data. Permissions follow the data flow (docs/dds.md, "Secure graph"):
# only the replay publishes raw images and IMU, only the enhancer enhanced
# images, only the backend odometry and frame acks; everyone may publish
# /lmsckf/status. Private keys are generated here, never committed.
set -euo pipefail

usage() { echo "usage: $0 KEYSTORE [--days N] [--protection data|full]" >&2; exit 2; }
[ $# -ge 1 ] || usage
KS=$1
shift
DAYS=3650
PROTECTION=data
while [ $# -gt 0 ]; do
  case "$1" in
    --days) DAYS=$2; shift 2 ;;
    --protection) PROTECTION=$2; shift 2 ;;
    *) usage ;;
  esac
done
case "$PROTECTION" in
  data) RTPS=NONE METADATA=NONE ;;
  full) RTPS=SIGN METADATA=ENCRYPT ;;
  *) usage ;;
esac
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$KS/public" "$KS/private" "$KS/enclaves"
chmod 700 "$KS/private"

openssl ecparam -name prime256v1 -genkey -noout -out "$KS/private/ca.key.pem"
chmod 600 "$KS/private/ca.key.pem"
openssl req -x509 -new -key "$KS/private/ca.key.pem" -subj "/CN=lmsckf test CA" -days "$DAYS" -sha256 \
  -out "$KS/public/ca.cert.pem"
for role in identity_ca permissions_ca; do
  ln -sfn ca.cert.pem "$KS/public/$role.cert.pem"
  ln -sfn ca.key.pem "$KS/private/$role.key.pem"
done

cat > "$KS/enclaves/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>${RTPS}</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>${METADATA}</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
openssl smime -sign -text -in "$KS/enclaves/governance.xml" -out "$KS/enclaves/governance.p7s" \
  -signer "$KS/public/permissions_ca.cert.pem" -inkey "$KS/private/permissions_ca.key.pem"

status=/lmsckf/status
raw="/cam0/image_raw /cam1/image_raw"
enhanced="/cam0/image_enhanced /cam1/image_enhanced"
odom="/lmsckf/odometry /lmsckf/odometry_imu"
# The calibration on the graph (dds/calibration_topics.h): only the replay (or a driver) publishes it.
calib="/cam0/camera_info /cam1/camera_info /tf_static /imu0/noise"
enclave() { "$HERE/create_enclave.sh" "$KS" "$@" --days "$DAYS" > /dev/null; }
enclave /lmsckf/replay --publish "$raw /imu0 $calib $status" --subscribe "$status /lmsckf/frame_ack"
enclave /lmsckf/stereo_enhancer --publish "$enhanced $status" --subscribe "$raw"
enclave /lmsckf/gyro_bias_corrector --publish "/lmsckf/gyro_bias /imu0/compensated $status" --subscribe "/imu0 $calib"
# Raw images too: the no-enhancer ablation graph feeds the tracker with them.
enclave /lmsckf/feature_tracker --publish "/lmsckf/features $status" \
  --subscribe "$raw $enhanced /imu0 /lmsckf/gyro_bias $calib"
enclave /lmsckf/msckf_backend --publish "$odom /lmsckf/frame_ack $status" \
  --subscribe "/lmsckf/features /imu0 /lmsckf/gyro_bias $calib"
# The planner side: odometry (and, for --stages, the intermediate topics).
enclave /lmsckf/odom_listener --publish "$status" \
  --subscribe "$odom $status /cam0/image_raw /cam0/image_enhanced /lmsckf/features"
enclave /lmsckf/status --publish "$status" --subscribe "$status"
echo "create_keystore: $KS (CA, governance, enclaves: $(cd "$KS/enclaves" && find . -name cert.pem | sed 's|^\./||;s|/cert.pem||' | sort | tr '\n' ' '))"
