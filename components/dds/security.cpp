#include "dds/security.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <filesystem>
#include <memory>

#include "common/error.h"

namespace lmsckf::dds {

namespace fs = std::filesystem;

namespace {

/// unique_ptr deleter calling OpenSSL's free function `Fn`.
template <auto Fn>
struct Free {
  template <typename T>
  void operator()(T* p) const {
    Fn(p);
  }
};
using Bio = std::unique_ptr<BIO, Free<BIO_free>>;
using Cert = std::unique_ptr<X509, Free<X509_free>>;

/// The last OpenSSL error as text (and clears the queue).
std::string sslError() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no OpenSSL detail";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

Bio openFile(const std::string& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(file, "missing (DDS-Security enclave file)");
  Bio b(BIO_new_file(file.c_str(), "r"));
  if (!b) throw InputError(file, "cannot be read: " + sslError());
  return b;
}

Cert loadCert(const std::string& file) {
  Bio b = openFile(file);
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) throw InputError(file, "is not a PEM X.509 certificate: " + sslError());
  return c;
}

std::string timeText(const ASN1_TIME* t) {
  Bio m(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(m.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(m.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

/// A store trusting exactly the CA in `ca_file`.
std::unique_ptr<X509_STORE, Free<X509_STORE_free>> trustOnly(const std::string& ca_file) {
  Cert ca = loadCert(ca_file);
  std::unique_ptr<X509_STORE, Free<X509_STORE_free>> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  return store;
}

/// `cert_file` valid now and issued by `ca_file`; errors name the failing one.
void checkCertificate(const std::string& cert_file, const std::string& ca_file) {
  Cert cert = loadCert(cert_file);
  auto store = trustOnly(ca_file);
  std::unique_ptr<X509_STORE_CTX, Free<X509_STORE_CTX_free>> ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) == 1) return;
  const int err = X509_STORE_CTX_get_error(ctx.get());
  const bool at_ca = X509_STORE_CTX_get_error_depth(ctx.get()) > 0;
  const std::string file = at_ca ? ca_file : cert_file;
  std::string why = X509_verify_cert_error_string(err);
  if (err == X509_V_ERR_CERT_HAS_EXPIRED && !at_ca)
    why += " (not after " + timeText(X509_get0_notAfter(cert.get())) + ")";
  if (err == X509_V_ERR_CERT_NOT_YET_VALID && !at_ca)
    why += " (not before " + timeText(X509_get0_notBefore(cert.get())) + ")";
  throw InputError(file, "certificate refused: " + why + (at_ca ? "" : " (checked against " + ca_file + ")"));
}

void checkPrivateKey(const std::string& key_file, const std::string& cert_file) {
  Bio b = openFile(key_file);
  std::unique_ptr<EVP_PKEY, Free<EVP_PKEY_free>> key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!key) throw InputError(key_file, "is not an unencrypted PEM private key: " + sslError());
  Cert cert = loadCert(cert_file);
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    throw InputError(key_file, "does not belong to the certificate " + cert_file);
}

/// An S/MIME document signed by the CA of `ca_file`, content unchanged.
void checkSigned(const std::string& file, const std::string& ca_file) {
  Bio b = openFile(file);
  BIO* content = nullptr;
  std::unique_ptr<PKCS7, Free<PKCS7_free>> p7(SMIME_read_PKCS7(b.get(), &content));
  Bio content_owner(content);
  if (!p7) throw InputError(file, "is not an S/MIME signed document (sign it with openssl smime -sign): " + sslError());
  auto store = trustOnly(ca_file);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    throw InputError(file, "signature does not verify against " + ca_file +
                               " (altered after signing, or signed by another CA): " + sslError());
}

}  // namespace

SecurityEnclave SecurityEnclave::inKeystore(const std::string& keystore, const std::string& enclave) {
  if (enclave.empty() || enclave.front() != '/')
    throw InputError("--enclave", "must be an absolute enclave name such as /lmsckf/replay, got '" + enclave + "'");
  if (enclave.find("..") != std::string::npos) throw InputError("--enclave", "must not contain '..': " + enclave);
  SecurityEnclave e;
  e.dir = (fs::absolute(keystore) / "enclaves" / enclave.substr(1)).lexically_normal().string();
  std::error_code ec;
  if (!fs::is_directory(e.dir, ec))
    throw InputError(e.dir, "no such enclave in keystore " + keystore + " (tools/security/create_enclave.sh)");
  return e;
}

void validateEnclave(const SecurityEnclave& e) {
  checkCertificate(e.identityCa(), e.identityCa());  // the CA itself valid now
  checkCertificate(e.certificate(), e.identityCa());
  checkPrivateKey(e.privateKey(), e.certificate());
  checkCertificate(e.permissionsCa(), e.permissionsCa());
  checkSigned(e.governance(), e.permissionsCa());
  checkSigned(e.permissions(), e.permissionsCa());
}

void addSecurityProperties(const SecurityEnclave& e, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& p = qos.properties().properties();
  auto file = [](const std::string& path) { return "file://" + path; };  // Fast DDS strips "file://"
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(e.identityCa()));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(e.certificate()));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(e.privateKey()));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(e.permissionsCa()));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(e.governance()));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(e.permissions()));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  // AES-128-GCM instead of the plugin's default 256-bit keys: the images are
  // the graph's volume and the shorter key schedule is measurably cheaper
  // (docs/dds.md, "Secure graph").
  p.emplace_back("dds.sec.crypto.keysize", "128");
}

}  // namespace lmsckf::dds
