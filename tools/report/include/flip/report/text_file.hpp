// Reading a run's or a sweep's files with a size bound: a file larger than the bound is refused
// before it is read (a report never holds an unbounded file in memory).
#pragma once

#include "flip/common/result.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace flip::report {

// Errors: the file cannot be stat'ed ("<file>: cannot read: <reason>"), or it has more than
// max_bytes ("<file>: N bytes, more than the M a report reads").
Status checkFileSize(const std::filesystem::path& file, std::uintmax_t max_bytes);

// The whole file. Errors as checkFileSize, or it cannot be opened.
Result<std::string> readTextFile(const std::filesystem::path& file, std::uintmax_t max_bytes);

}  // namespace flip::report
