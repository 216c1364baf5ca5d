#pragma once
// DDS-Security for a participant (Fast DDS' builtin plugins: authentication
// builtin.PKI-DH, access control builtin.Access-Permissions, cryptography
// builtin.AES-GCM-GMAC), from one enclave of an SROS2-layout keystore
// (tools/security/create_keystore.sh):
//   KEYSTORE/enclaves/<enclave>/{identity_ca.cert.pem, cert.pem, key.pem,
//                                permissions_ca.cert.pem, governance.p7s, permissions.p7s}
// the files and names rmw_fastrtps loads for ROS_SECURITY_KEYSTORE + --enclave.
// Before the participant is created every file is checked here, so that a bad
// one is refused at start with an error that names it (Fast DDS itself only
// logs and returns no participant): readable, the certificate valid now and
// issued by the identity CA, the key matching it, governance and permissions
// S/MIME-signed by the permissions CA and unchanged since.
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>

namespace lmsckf::dds {

struct SecurityEnclave {
  std::string dir;  ///< KEYSTORE/enclaves/<enclave>
  std::string identityCa() const { return dir + "/identity_ca.cert.pem"; }
  std::string certificate() const { return dir + "/cert.pem"; }
  std::string privateKey() const { return dir + "/key.pem"; }
  std::string permissionsCa() const { return dir + "/permissions_ca.cert.pem"; }
  std::string governance() const { return dir + "/governance.p7s"; }
  std::string permissions() const { return dir + "/permissions.p7s"; }

  /// KEYSTORE/enclaves + `enclave` ("/lmsckf/replay"); InputError for a
  /// relative enclave name or ".." in it.
  static SecurityEnclave inKeystore(const std::string& keystore, const std::string& enclave);
};

/// Throws InputError(file, why) for the first file that is missing, unreadable,
/// expired, not issued by its CA, not signed by the permissions CA or altered.
void validateEnclave(const SecurityEnclave& enclave);

/// Adds the dds.sec.* properties of the three builtin plugins for `enclave`.
void addSecurityProperties(const SecurityEnclave& enclave, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace lmsckf::dds
