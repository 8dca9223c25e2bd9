#include "flip/report/text_file.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

namespace flip::report {

Status checkFileSize(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return Error{file.string() + ": cannot read: " + ec.message()};
  if (size > max_bytes) {
    return Error{file.string() + ": " + std::to_string(size) + " bytes, more than the " +
                 std::to_string(max_bytes) + " a report reads"};
  }
  return Status::success();
}

Result<std::string> readTextFile(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  if (Status size = checkFileSize(file, max_bytes); !size) return size.error();
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string() + ": cannot open"};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace flip::report
