// Line writers flushed on a wall period, CSV number formatting, atomic file replacement.
#include "flip/recorder/row_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

namespace flip::recorder {
namespace {

std::string reason() { return std::strerror(errno); }

// Writes all of data to fd, retrying on EINTR and short writes.
bool writeAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

Result<std::unique_ptr<RowWriter>> RowWriter::open(const std::filesystem::path& path,
                                                   std::string_view header) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Error{path.string() + ": cannot open: " + reason()};
  std::unique_ptr<RowWriter> writer(new RowWriter(path, fd));
  if (!header.empty()) {
    writer->buffer_.append(header);
    writer->buffer_.push_back('\n');
    const Status s = writer->flush();
    if (!s) return s.error();
  }
  return writer;
}

namespace {

// Length of `fd`'s content up to and including its last newline (0 when it has none).
Result<off_t> completeLength(int fd, off_t size, const std::filesystem::path& path) {
  constexpr off_t kChunk = 4096;
  char buf[kChunk];
  for (off_t end = size; end > 0;) {
    const off_t begin = end > kChunk ? end - kChunk : 0;
    const ssize_t n = ::pread(fd, buf, static_cast<size_t>(end - begin), begin);
    if (n != end - begin) return Error{path.string() + ": read failed: " + reason()};
    for (ssize_t i = n; i > 0; --i) {
      if (buf[i - 1] == '\n') return begin + i;
    }
    end = begin;
  }
  return off_t{0};
}

// True when the file starts with `header` and a newline.
bool startsWithHeader(int fd, std::string_view header) {
  std::string first(header.size() + 1, '\0');
  const ssize_t n = ::pread(fd, first.data(), first.size(), 0);
  return n == static_cast<ssize_t>(first.size()) && first.compare(0, header.size(), header) == 0 &&
         first.back() == '\n';
}

}  // namespace

Result<std::unique_ptr<RowWriter>> RowWriter::openForAppend(const std::filesystem::path& path,
                                                            std::string_view header,
                                                            uint64_t* cut_bytes) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) return Error{path.string() + ": cannot open: " + reason()};
  std::unique_ptr<RowWriter> writer(new RowWriter(path, fd));
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Error{path.string() + ": cannot stat: " + reason()};
  if (!S_ISREG(st.st_mode)) return Error{path.string() + ": not a regular file"};
  const Result<off_t> complete = completeLength(fd, st.st_size, path);
  if (!complete) return complete.error();
  if (cut_bytes != nullptr) *cut_bytes = static_cast<uint64_t>(st.st_size - *complete);
  if (*complete != st.st_size && ::ftruncate(fd, *complete) != 0) {
    return Error{path.string() + ": cannot cut its unfinished last line: " + reason()};
  }
  if (*complete == 0) {
    if (!header.empty()) {
      writer->buffer_.append(header);
      writer->buffer_.push_back('\n');
      const Status s = writer->flush();
      if (!s) return s.error();
    }
  } else if (!header.empty() && !startsWithHeader(fd, header)) {
    return Error{path.string() + ": cannot append: its first line is not the header " +
                 std::string(header.substr(0, 40)) + "..."};
  }
  return writer;
}

RowWriter::RowWriter(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}

RowWriter::~RowWriter() {
  (void)flush();
  if (fd_ >= 0) ::close(fd_);
}

void RowWriter::append(std::string_view line) {
  buffer_.append(line);
  buffer_.push_back('\n');
  ++lines_;
}

Status RowWriter::flush() {
  if (buffer_.empty()) return Status::success();
  if (!writeAll(fd_, buffer_.data(), buffer_.size())) {
    return Error{path_.string() + ": write failed: " + reason()};
  }
  buffer_.clear();
  return Status::success();
}

Status RowWriter::flushIfDue(double now_s, double period_s) {
  if (last_flush_s_ >= 0.0 && now_s - last_flush_s_ < period_s) return Status::success();
  last_flush_s_ = now_s;
  return flush();
}

std::string formatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof(text), value);
  if (ec != std::errc()) return "nan";
  return std::string(text, end);
}

void CsvLine::separate() {
  if (!text_.empty()) text_.push_back(',');
}

CsvLine& CsvLine::add(double value) {
  separate();
  text_ += formatNumber(value);
  return *this;
}

CsvLine& CsvLine::add(int64_t value) {
  separate();
  text_ += std::to_string(value);
  return *this;
}

CsvLine& CsvLine::add(uint64_t value) {
  separate();
  text_ += std::to_string(value);
  return *this;
}

CsvLine& CsvLine::add(std::string_view text) {
  separate();
  text_.append(text);
  return *this;
}

Status writeFileAtomically(const std::filesystem::path& path, std::string_view content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Error{tmp.string() + ": cannot open: " + reason()};
  const bool written = writeAll(fd, content.data(), content.size());
  const std::string why = written ? "" : reason();
  ::close(fd);
  if (!written) {
    ::unlink(tmp.c_str());
    return Error{tmp.string() + ": write failed: " + why};
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string rename_why = reason();
    ::unlink(tmp.c_str());
    return Error{path.string() + ": rename failed: " + rename_why};
  }
  return Status::success();
}

}  // namespace flip::recorder
