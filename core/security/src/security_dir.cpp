// The file names of a run's security directory.
#include "flip/security/security_dir.hpp"

namespace flip::security {

SecurityDir SecurityDir::ofRun(const std::filesystem::path& run_dir) {
  return SecurityDir(run_dir / "security");
}

IdentityFiles SecurityDir::identity(const std::string& name) const {
  return {dir_ / (name + "_cert.pem"), dir_ / (name + "_key.pem"),
          dir_ / (name + "_permissions.p7s")};
}

}  // namespace flip::security
