// A DDS domain id reserved for one run by flock()ed lock files, so that two runs on one host never
// share a domain (or each other's RTPS ports). The lock is released when the lease is destroyed
// or the launcher dies.
#pragma once

#include "flip/common/result.hpp"

#include <filesystem>
#include <vector>

namespace flip::launch {

struct DomainLeaseParams {
  std::filesystem::path lock_dir = "/tmp/flip-domains";  // shared by every flip run on the host
  int participants = 22;  // DDS participants of the run (world, recorder, agents); sets the span
  int first_domain = 10;  // candidates first_domain..last_domain; the range keeps every RTPS port
  int last_domain = 100;  // (7400 + 250 d + ...) below Linux's ephemeral range (32768)
};

// Domains a run needs with the default RTPS port mapping (domain gain 250, participant gain 2,
// unicast offsets 10 and 11): participant p uses ports 7400 + 250 d + 11 + 2 p, so more than
// about 120 participants spill into the next domain's ports, which must be reserved too.
int domainSpan(int participants);

class DomainLease {
 public:
  // Locks the first domain d (and d+1 .. d+span-1) that no other run holds.
  static Result<DomainLease> acquire(const DomainLeaseParams& params);
  // Locks exactly `domain` (and its span); fails if another run holds any of them.
  static Result<DomainLease> acquireExactly(const DomainLeaseParams& params, int domain);

  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&& other) noexcept;
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  ~DomainLease();

  int domain() const { return domain_; }
  int span() const { return static_cast<int>(fds_.size()); }

 private:
  DomainLease(int domain, std::vector<int> fds) : domain_(domain), fds_(std::move(fds)) {}
  void release();

  int domain_ = -1;
  std::vector<int> fds_;  // one open, flock()ed descriptor per reserved domain id
};

}  // namespace flip::launch
