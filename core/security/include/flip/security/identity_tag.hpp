// The identity tag (GUID prefix bytes 0..5) Fast DDS's PKI-DH gives the participant that
// authenticates with a certificate: computed from the certificate's subject with libcrypto, the
// same digest the plugin takes (X509_NAME_digest, SHA-256).
#pragma once

#include <filesystem>

#include "flip/common/result.hpp"
#include "flip/protocol/sender_id.hpp"

namespace flip::security {

// Errors name the file: "<path>: not a PEM certificate".
Result<protocol::IdentityTag> identityTagOfCertificate(const std::filesystem::path& pem);

}  // namespace flip::security
