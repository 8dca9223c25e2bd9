#include "flip/report/csv_table.hpp"

#include "flip/report/text_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <system_error>

namespace flip::report {

void splitCsvLine(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        field += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(std::move(field));
}

std::optional<double> parseNumber(std::string_view field) {
  while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
  while (!field.empty() && field.back() == ' ') field.remove_suffix(1);
  if (field.empty()) return std::nullopt;
  if (field.front() == '+') field.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size()) return std::nullopt;
  return value;
}

CsvTable::CsvTable(std::vector<std::string> header, std::vector<std::vector<std::string>> rows)
    : header_(std::move(header)), rows_(std::move(rows)) {}

std::optional<std::size_t> CsvTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  return std::nullopt;
}

std::vector<double> CsvTable::numbers(std::string_view name) const {
  const auto column = find(name);
  if (!column) return {};
  std::vector<double> out;
  out.reserve(rows_.size());
  for (const auto& row : rows_) {
    const auto v = *column < row.size() ? parseNumber(row[*column]) : std::nullopt;
    out.push_back(v.value_or(std::nan("")));
  }
  return out;
}

CsvTable parseCsv(std::string_view text) {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> fields;
  bool have_header = false;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const bool complete = end != std::string_view::npos;
    const std::string_view line = complete ? text.substr(0, end) : text;
    text = complete ? text.substr(end + 1) : std::string_view{};
    if (line.empty() || line == "\r") continue;
    splitCsvLine(line, fields);
    if (!have_header) {
      header = fields;
      have_header = true;
    } else if (complete || fields.size() == header.size()) {
      rows.push_back(fields);
    }
  }
  return CsvTable(std::move(header), std::move(rows));
}

Status forEachCsvRow(const std::filesystem::path& file,
                     const std::function<void(const std::vector<std::string>&)>& header,
                     const std::function<void(const std::vector<std::string>&)>& row,
                     std::uintmax_t max_bytes) {
  if (Status size = checkFileSize(file, max_bytes); !size) return size;
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string() + ": cannot open"};
  std::vector<std::string> fields;
  std::size_t columns = 0;
  bool have_header = false;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line == "\r") continue;
    splitCsvLine(line, fields);
    if (!have_header) {
      columns = fields.size();
      have_header = true;
      header(fields);
    } else if (!in.eof() || fields.size() == columns) {  // a half-written last line is left out
      row(fields);
    }
  }
  return Status::success();
}

Result<CsvTable> readCsvFile(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  const Status read = forEachCsvRow(
      file, [&](const std::vector<std::string>& h) { header = h; },
      [&](const std::vector<std::string>& r) { rows.push_back(r); }, max_bytes);
  if (!read) return read.error();
  return CsvTable(std::move(header), std::move(rows));
}

}  // namespace flip::report
