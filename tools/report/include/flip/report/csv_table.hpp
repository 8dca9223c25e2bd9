// Reading the recorder's and the sweep's CSV files (RFC 4180: a header line, commas, fields
// optionally in double quotes with "" for a quote). Pure parsing plus a bounded file reader.
#pragma once

#include "flip/common/result.hpp"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flip::report {

// Splits one line into its fields (quotes removed). An unterminated quote takes the rest of the
// line into the last field.
void splitCsvLine(std::string_view line, std::vector<std::string>& fields);

// A number from a field: nullopt for an empty or non-numeric field; "nan"/"inf" parse as such.
std::optional<double> parseNumber(std::string_view field);

class CsvTable {
 public:
  CsvTable() = default;
  CsvTable(std::vector<std::string> header, std::vector<std::vector<std::string>> rows);

  const std::vector<std::string>& header() const { return header_; }
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }
  std::size_t size() const { return rows_.size(); }
  // Column index by name, or nullopt.
  std::optional<std::size_t> find(std::string_view name) const;
  // The named column as numbers (NaN where a field is missing or not a number); empty when the
  // column does not exist.
  std::vector<double> numbers(std::string_view name) const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Parses a whole CSV text; an empty text is an empty table. A last line without its newline
// (a file being written) counts only when it has as many fields as the header.
CsvTable parseCsv(std::string_view text);

// Files larger than this are refused rather than read (a run of 120 agents for 10 minutes at
// 10 Hz writes 50 MB of positions).
inline constexpr std::uintmax_t kMaxCsvBytes = std::uintmax_t{1} << 30;

// Calls `row` for every data line of `file` after its header (`header` first, once), streaming:
// memory stays one line. Errors: missing or unreadable file, larger than max_bytes.
Status forEachCsvRow(const std::filesystem::path& file,
                     const std::function<void(const std::vector<std::string>&)>& header,
                     const std::function<void(const std::vector<std::string>&)>& row,
                     std::uintmax_t max_bytes = kMaxCsvBytes);

// The whole file as a table. Errors as forEachCsvRow.
Result<CsvTable> readCsvFile(const std::filesystem::path& file,
                             std::uintmax_t max_bytes = kMaxCsvBytes);

}  // namespace flip::report
