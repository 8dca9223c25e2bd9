// What a command line asked for: the options, or the help text. Every FLIP process parses its
// options with CLI11 (flip/common/cli_app.hpp), so they all share one --help layout, one error
// form and CLI11's range checks.
#pragma once

#include <string>
#include <variant>

namespace flip::cli {

struct HelpRequested {
  std::string text;  // the usage, for stdout (exit 0)
};
template <typename Options>
using Parsed = std::variant<Options, HelpRequested>;

}  // namespace flip::cli
