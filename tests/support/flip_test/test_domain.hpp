// A DDS domain for a loopback test that no other process on this host holds: tests of one ctest
// -j run, and flip runs, lock their domains with the launcher's DomainLease. Domains picked from
// the pid collided between two tests started side by side (pids a few apart), which then never
// matched: one test in four under `ctest -L dds -j2`.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <map>

#include "flip/launch/domain_lease.hpp"

namespace flip::testing {

// The domain for `key` in this test process: the first call with a key locks a new domain of
// 20..109 (clear of the launcher's 1..19), held until the process exits; later calls with the
// same key return it, so a test's participants meet and a test that needs several separate
// domains uses several keys. `participants` above one domain's room (245) also locks the domains
// its ports spill into (DomainLease's span), so a test may use d + 1 then.
inline uint32_t leaseTestDomain(uint32_t key = 0, int participants = 16) {
  static std::map<uint32_t, launch::DomainLease> held;
  if (auto it = held.find(key); it != held.end()) {
    return static_cast<uint32_t>(it->second.domain());
  }
  launch::DomainLeaseParams params;
  params.first_domain = 20;
  params.last_domain = 109;
  params.participants = participants;
  Result<launch::DomainLease> lease = launch::DomainLease::acquire(params);
  if (!lease) {
    ADD_FAILURE() << "no free test domain: " << lease.error().message;
    return 20;
  }
  const auto domain = static_cast<uint32_t>(lease->domain());
  held.emplace(key, std::move(lease).value());
  return domain;
}

}  // namespace flip::testing
