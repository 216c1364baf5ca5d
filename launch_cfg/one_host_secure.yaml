# one_host.yaml with DDS-Security on: every process authenticates with its own
# identity (builtin.PKI-DH), may publish and subscribe only what its permissions
# grant (builtin.Access-Permissions: the data flow of docs/dds.md), and all
# data, discovery and liveliness are encrypted, every RTPS message signed
# (builtin.AES-GCM-GMAC). The keystore (SROS2 layout, enclaves /lmsckf/<name>)
# is made once, with a test CA, by
#   tools/security/create_keystore.sh /tmp/lmsckf_keystore
#   build/bin/lmsckf_launch launch_cfg/one_host_secure.yaml --set dataset=DIR [--set keystore=DIR]
# lmsckf_status and other tools join with --keystore DIR (enclave /lmsckf/status, ...).
base: one_host.yaml
vars:
  keystore: /tmp/lmsckf_keystore
keystore: ${keystore}
