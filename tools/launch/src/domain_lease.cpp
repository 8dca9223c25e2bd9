// DDS domain id leases: one lock file per domain id under a shared directory, held with flock().
#include "flip/launch/domain_lease.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace flip::launch {
namespace {

constexpr int kParticipantGain = 2;
constexpr int kUserUnicastOffset = 11;

// Opens and locks <dir>/domain-<d>.lock without waiting; -1 when another run holds it. The lock
// directory is shared with other users, so a lock file may have been planted: a symlink is never
// followed (O_NOFOLLOW) and counts as taken, and only a regular file this user owns is widened
// to mode 0666 (fchmod through a planted link could otherwise expose one of our files).
int lockDomain(const std::filesystem::path& dir, int domain, std::string& error) {
  const std::string path = (dir / ("domain-" + std::to_string(domain) + ".lock")).string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd < 0) {
    if (errno == ELOOP) return -1;  // a symlink: not ours, treat the domain as taken
    error = path + ": " + std::strerror(errno);
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return -1;
  }
  if (st.st_uid == ::geteuid()) {
    ::fchmod(fd, 0666);  // other users' runs must be able to lock it too (umask would narrow it)
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// The shared lock directory: created with the sticky bit like /tmp (nobody deletes another user's
// lock files). An existing one must be a real directory, not a symlink, and either ours or sticky.
Status prepareDir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{"flip_launch: cannot create " + dir.string() + ": " + ec.message()};
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    return Error{"flip_launch: lock directory " + dir.string() +
                 " is not a directory (a symlink is refused)"};
  }
  if (st.st_uid == ::geteuid()) {
    ::chmod(dir.c_str(), 01777);
  } else if ((st.st_mode & S_ISVTX) == 0 && (st.st_mode & (S_IWGRP | S_IWOTH)) != 0) {
    return Error{"flip_launch: lock directory " + dir.string() +
                 " belongs to another user and is writable by others without the sticky bit"};
  }
  return {};
}

// Locks d .. d+span-1 or nothing; the returned vector is empty when any of them is taken.
std::vector<int> lockSpan(const std::filesystem::path& dir, int domain, int span,
                          std::string& error) {
  std::vector<int> fds;
  for (int k = 0; k < span; ++k) {
    const int fd = lockDomain(dir, domain + k, error);
    if (fd < 0) {
      for (int f : fds) ::close(f);
      return {};
    }
    fds.push_back(fd);
  }
  return fds;
}

}  // namespace

int domainSpan(int participants, int domain_id_gain) {
  const int last_port_offset =
      kUserUnicastOffset + kParticipantGain * std::max(0, participants - 1);
  return 1 + last_port_offset / std::max(1, domain_id_gain);
}

Result<DomainLease> DomainLease::acquire(const DomainLeaseParams& params) {
  if (const Status s = prepareDir(params.lock_dir); !s) return s.error();
  const int span = domainSpan(params.participants, params.domain_id_gain);
  std::string error;
  for (int d = params.first_domain; d + span - 1 <= params.last_domain; ++d) {
    std::vector<int> fds = lockSpan(params.lock_dir, d, span, error);
    if (!fds.empty()) return DomainLease(d, std::move(fds));
    if (!error.empty()) return Error{"flip_launch: cannot lock a domain id: " + error};
  }
  return Error{"flip_launch: every DDS domain id in " + std::to_string(params.first_domain) + ".." +
               std::to_string(params.last_domain) + " is held by another run (locks in " +
               params.lock_dir.string() + ")"};
}

Result<DomainLease> DomainLease::acquireExactly(const DomainLeaseParams& params, int domain) {
  if (const Status s = prepareDir(params.lock_dir); !s) return s.error();
  std::string error;
  std::vector<int> fds = lockSpan(params.lock_dir, domain,
                                  domainSpan(params.participants, params.domain_id_gain), error);
  if (!fds.empty()) return DomainLease(domain, std::move(fds));
  if (!error.empty()) {
    return Error{"flip_launch: cannot lock domain " + std::to_string(domain) + ": " + error};
  }
  return Error{"flip_launch: DDS domain " + std::to_string(domain) +
               " (or the next one its ports reach) is held by another run"};
}

DomainLease::DomainLease(DomainLease&& other) noexcept
    : domain_(other.domain_), fds_(std::move(other.fds_)) {
  other.fds_.clear();
}

DomainLease& DomainLease::operator=(DomainLease&& other) noexcept {
  if (this != &other) {
    release();
    domain_ = other.domain_;
    fds_ = std::move(other.fds_);
    other.fds_.clear();
  }
  return *this;
}

DomainLease::~DomainLease() { release(); }

void DomainLease::release() {
  for (int fd : fds_) ::close(fd);  // closing the last descriptor drops the flock
  fds_.clear();
}

}  // namespace flip::launch
