# two_hosts.yaml with DDS-Security on (as one_host_secure.yaml): the sensor
# streams, status and frame acks cross the link encrypted and signed. Copy the
# same keystore to both hosts (each host needs only the enclaves of its own
# components, the public/ CA certificates and enclaves/governance.p7s; never
# private/). Run on each host:
#   sensor host:    build/bin/lmsckf_launch launch_cfg/two_hosts_secure.yaml --host sensor --set dataset=DIR [--set calib=PATH]
#   estimator host: build/bin/lmsckf_launch launch_cfg/two_hosts_secure.yaml --host estimator
base: two_hosts.yaml
vars:
  keystore: /tmp/lmsckf_keystore
keystore: ${keystore}
