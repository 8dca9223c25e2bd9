// The recorder's files: line-oriented writers (CSV, JSON lines) that buffer whole lines and
// flush them on a wall-time period, CSV formatting, and atomic whole-file replacement.
#pragma once

#include "flip/common/result.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace flip::recorder {

// Appends lines to one file. Lines are buffered and written by flush() with whole lines only,
// so a reader (or a crash) never sees half a line unless it reads during a write; a crash
// loses at most the lines since the last flush.
class RowWriter {
 public:
  // Creates (truncates) `path` and writes `header` (a first line, none when empty).
  // Errors: "<path>: cannot open: <reason>".
  static Result<std::unique_ptr<RowWriter>> open(const std::filesystem::path& path,
                                                 std::string_view header);
  // Opens `path` to append to it (a restarted recorder): a missing or empty file is created with
  // `header`; otherwise the last line is cut if it has no newline (a write the kill interrupted),
  // and a file whose first line is not `header` is refused (it is not this file's format).
  // cut_bytes, when given, receives how many bytes were cut.
  static Result<std::unique_ptr<RowWriter>> openForAppend(const std::filesystem::path& path,
                                                          std::string_view header,
                                                          uint64_t* cut_bytes = nullptr);
  ~RowWriter();  // flushes
  RowWriter(const RowWriter&) = delete;
  RowWriter& operator=(const RowWriter&) = delete;

  void append(std::string_view line);  // one line, without the newline
  // Writes the buffered lines. Errors: "<path>: write failed: <reason>" (the lines are kept).
  Status flush();
  // Flushes when at least period_s passed since the last flush (now_s on any one clock).
  Status flushIfDue(double now_s, double period_s);

  const std::filesystem::path& path() const { return path_; }
  uint64_t lines() const { return lines_; }  // appended, header excluded
  size_t bufferedBytes() const { return buffer_.size(); }

 private:
  RowWriter(std::filesystem::path path, int fd);

  std::filesystem::path path_;
  int fd_ = -1;
  std::string buffer_;
  uint64_t lines_ = 0;
  double last_flush_s_ = -1.0;
};

// A number as CSV and JSON-lines text: shortest round-trip form ("%.17g" trimmed), "nan",
// "inf", "-inf" for non-finite values.
std::string formatNumber(double value);

// Builds one CSV line; fields are separated by commas. Text fields are written as given (the
// recorder only writes identifiers without commas or quotes).
class CsvLine {
 public:
  CsvLine& add(double value);
  CsvLine& add(int64_t value);
  CsvLine& add(uint64_t value);
  CsvLine& add(int value) { return add(static_cast<int64_t>(value)); }
  CsvLine& add(uint32_t value) { return add(static_cast<uint64_t>(value)); }
  CsvLine& add(std::string_view text);
  const std::string& str() const { return text_; }

 private:
  void separate();
  std::string text_;
};

// Writes `content` to a temporary file in the same directory and renames it over `path`, so a
// reader sees the old or the new file, never part of one. Errors name the path.
Status writeFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace flip::recorder
