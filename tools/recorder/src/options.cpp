// Parsing flip_recorder's arguments.
#include "flip/recorder/options.hpp"

#include <charconv>

namespace flip::recorder {
namespace {

Result<uint32_t> parseIndex(const std::string& name, const std::string& text, uint32_t max) {
  uint32_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || value > max) {
    return Error{"flip_recorder: " + name + ": expected an integer in [0, " + std::to_string(max) +
                 "], got '" + text + "'"};
  }
  return value;
}

}  // namespace

Result<Options> parseOptions(const std::vector<std::string>& args) {
  Options o;
  bool has_scenario = false;
  bool has_domain = false;
  bool has_index = false;
  bool has_dir = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& key = args[i];
    if (key == "--no-positions") {
      o.positions = false;
      continue;
    }
    const bool known =
        key == "--scenario" || key == "--domain" || key == "--index" || key == "--run-dir";
    if (!known) return Error{"flip_recorder: unknown argument '" + key + "'"};
    if (i + 1 >= args.size()) return Error{"flip_recorder: " + key + ": missing value"};
    const std::string& value = args[++i];
    if (key == "--scenario") {
      o.scenario = value;
      has_scenario = true;
    } else if (key == "--run-dir") {
      o.run_dir = value;
      has_dir = true;
    } else {
      const Result<uint32_t> v = parseIndex(key, value, key == "--domain" ? 232 : 100000);
      if (!v) return v.error();
      (key == "--domain" ? o.domain : o.index) = *v;
      (key == "--domain" ? has_domain : has_index) = true;
    }
  }
  if (!has_scenario) return Error{"flip_recorder: --scenario: required"};
  if (!has_domain) return Error{"flip_recorder: --domain: required"};
  if (!has_index) return Error{"flip_recorder: --index: required"};
  if (!has_dir) return Error{"flip_recorder: --run-dir: required"};
  return o;
}

}  // namespace flip::recorder
