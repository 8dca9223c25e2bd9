// Makes a run's DDS-Security files with Debian's openssl CLI: an EC P-256 CA, one identity
// certificate and key per participant, the governance and each identity's permissions, both
// S/MIME signed by the CA (`-text`: Fast DDS verifies the text/plain part).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "flip/common/result.hpp"
#include "flip/security/documents.hpp"
#include "flip/security/security_dir.hpp"

namespace flip::security {

struct PkiParams {
  std::string openssl = "openssl";  // the CLI (looked up in PATH)
  int64_t now_s = 0;                // Unix time the validity counts from; 0 = now
  int validity_days = 7;            // certificates and grants; a day of slack before now_s
};

// Creates `dir` (mode 0700; it must not exist yet, so no run reuses another's keys) and every file
// of SecurityDir in it; private keys get mode 0600. Errors name the step and where its output
// went, e.g. "security: openssl req -x509 (identity flip_agent_3) failed with exit code 1 (its
// output: <dir>/openssl.log)", or "security: 'openssl' not found (install Debian's openssl:
// tools/setup.sh)".
Status createRunPki(const SecurityDir& dir, const std::vector<Identity>& identities,
                    uint32_t domain, const PkiParams& params = {});

}  // namespace flip::security
