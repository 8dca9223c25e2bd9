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
  int participants = 23;  // DDS participants of the run (agents, world, recorder, tools)
  // RTPS port mapping of idl/flip_dds_profile.xml: port = 7400 + gain * domain + offset; the
  // profile raises the domain gain from 250 to 500 (room for 244 participants per domain).
  int domain_id_gain = 500;
  // Candidate domains. 1..19 keeps every port far below Linux's ephemeral range (32768) and clear
  // of domain 0 (other DDS users) and of 20..109 (the transport's loopback tests pick from those).
  int first_domain = 1;
  int last_domain = 19;
};

// Domains a run needs: participant p uses ports up to 7400 + gain * d + 11 + 2 p (unicast user
// traffic, participant gain 2), so a run with more participants than one domain's ports hold
// spills into the next domain's ports, which must then be reserved too.
int domainSpan(int participants, int domain_id_gain = 500);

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
