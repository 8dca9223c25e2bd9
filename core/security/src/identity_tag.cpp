// SHA-256 of a certificate's DER subject, shifted into the prefix bits (protocol::SenderDirectory).
#include "flip/security/identity_tag.hpp"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cstdio>
#include <memory>

namespace flip::security {

Result<protocol::IdentityTag> identityTagOfCertificate(const std::filesystem::path& pem) {
  const std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(pem.c_str(), "r"), &std::fclose);
  if (!file) {
    return Error{pem.string() + ": cannot open the certificate"};
  }
  const std::unique_ptr<X509, void (*)(X509*)> cert(
      PEM_read_X509(file.get(), nullptr, nullptr, nullptr), &X509_free);
  if (!cert) {
    return Error{pem.string() + ": not a PEM certificate"};
  }
  std::array<uint8_t, protocol::kSubjectDigestSize> digest{};
  unsigned int length = 0;
  if (X509_NAME_digest(X509_get_subject_name(cert.get()), EVP_sha256(), digest.data(), &length) !=
          1 ||
      length != digest.size()) {
    return Error{pem.string() + ": cannot digest the certificate subject"};
  }
  return protocol::identityTagFromSubjectDigest(digest);
}

}  // namespace flip::security
