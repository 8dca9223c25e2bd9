// Helpers for the loopback DDS tests: leased domains (so parallel ctest runs and other
// engineers' runs do not meet), participant configs, and polling with a deadline.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "flip/transport/participant.hpp"
#include "flip_test/test_domain.hpp"

namespace flip::transport::testing {

// A domain of 20..109 no other process on the host holds; one per offset in this process
// (with the domains a layout of `participants` spills into).
inline uint32_t testDomain(uint32_t offset = 0, int participants = 16) {
  return flip::testing::leaseTestDomain(offset, participants);
}

inline ParticipantConfig config(uint32_t domain, uint32_t index, uint32_t count, uint32_t agents) {
  ParticipantConfig c;
  c.domain_id = domain;
  c.participant_index = index;
  c.participant_count = count;
  c.agent_count = agents;
  c.name = "flip_test_" + std::to_string(index);
  return c;
}

inline std::unique_ptr<Participant> make(const ParticipantConfig& c) {
  Result<std::unique_ptr<Participant>> p = Participant::create(c);
  if (!p) {
    ADD_FAILURE() << p.error().message;
    return nullptr;
  }
  return std::move(p).value();
}

// Polls `done` every 10 ms until it holds or `timeout` passes; returns whether it held.
inline bool waitUntil(const std::function<bool()>& done,
                      std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace flip::transport::testing
