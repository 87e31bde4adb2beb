#pragma once
// Shared set-up of the tests that open Cyclone DDS participants: the loopback configuration as
// CYCLONEDDS_URI (the interop notes' settings, src/dds/cyclonedds-loopback.xml) and a domain id
// of the test's own from 100-199 (tests/dds/CMakeLists.txt lists who has which), so tests
// running in parallel never meet.

#include <chrono>
#include <cstdlib>
#include <functional>
#include <thread>

#include <dds/dds.h>

#include "dtmpc/dds/entities.h"

namespace dtmpc::dds::testing {

inline void use_loopback_config() { setenv("CYCLONEDDS_URI", kLoopbackConfig, /*overwrite=*/1); }

/// Polls `done` every 10 ms until it holds or `timeout` passes; returns whether it held.
inline bool wait_for(const std::function<bool()>& done,
                     std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

}  // namespace dtmpc::dds::testing
