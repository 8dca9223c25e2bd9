// Where a run's DDS-Security files live: <run>/security/ holds the CA, the governance and, per
// identity, its certificate, private key (mode 0600) and signed permissions. Pure paths.
#pragma once

#include <filesystem>
#include <string>

namespace flip::security {

struct IdentityFiles {
  std::filesystem::path certificate;  // <name>_cert.pem
  std::filesystem::path private_key;  // <name>_key.pem
  std::filesystem::path permissions;  // <name>_permissions.p7s (signed)
};

class SecurityDir {
 public:
  explicit SecurityDir(std::filesystem::path dir) : dir_(std::move(dir)) {}
  // <run>/security
  static SecurityDir ofRun(const std::filesystem::path& run_dir);

  const std::filesystem::path& path() const { return dir_; }
  std::filesystem::path caCertificate() const { return dir_ / "ca_cert.pem"; }
  std::filesystem::path caKey() const { return dir_ / "ca_key.pem"; }
  std::filesystem::path governance() const { return dir_ / "governance.p7s"; }
  std::filesystem::path opensslLog() const { return dir_ / "openssl.log"; }
  IdentityFiles identity(const std::string& name) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace flip::security
