// Base64 (RFC 4648, with padding) of raw bytes: how the report carries typed arrays (positions as
// little-endian float32) to the page, a third of the size of the same numbers as JSON text.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flip::report {

std::string encodeBase64(std::string_view bytes);
// The bytes of a base64 text (what Chromium returns a screenshot as); nullopt on a character
// outside the alphabet or a bad length.
std::optional<std::string> decodeBase64(std::string_view text);

// The floats' bytes as stored (little-endian on every host this runs on), encoded.
std::string encodeFloat32(const std::vector<float>& values);
std::string encodeUint8(const std::vector<std::uint8_t>& values);

}  // namespace flip::report
