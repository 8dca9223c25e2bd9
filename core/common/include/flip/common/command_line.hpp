// What a command line asked for: the options, or the help text. Every FLIP process parses its
// options with CLI11 (flip/common/cli_app.hpp), so they all share one --help layout, one error
// form and CLI11's range checks.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <variant>

#include "flip/common/result.hpp"

namespace flip::cli {

struct HelpRequested {
  std::string text;  // the usage, for stdout (exit 0)
};
template <typename Options>
using Parsed = std::variant<Options, HelpRequested>;

// What main() returns for a command line that does not run: 2 after printing the usage mistake
// to stderr, 0 after printing the help to stdout; nullopt when the options are there to run with.
template <typename Options>
std::optional<int> exitStatusFor(const Result<Parsed<Options>>& parsed) {
  if (!parsed) {
    std::fprintf(stderr, "%s\n", parsed.error().message.c_str());
    return 2;
  }
  if (const auto* help = std::get_if<HelpRequested>(&*parsed)) {
    std::fputs(help->text.c_str(), stdout);
    return 0;
  }
  return std::nullopt;
}

}  // namespace flip::cli
