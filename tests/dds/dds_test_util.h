#pragma once
// Shared set-up of the tests that open Cyclone DDS participants: the loopback configuration as
// CYCLONEDDS_URI (the interop notes' settings, src/dds/cyclonedds-loopback.xml) with a discovery
// tag of the test process, and a domain id of the test's own from 100-199 (tests/dds/CMakeLists.txt
// lists who has which), so tests running in parallel never meet.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "dtmpc/dds/entities.h"

#include <unistd.h>

namespace dtmpc::dds::testing {

/// The loopback configuration plus a discovery tag of this test process (its pid), inherited by
/// the processes it starts: participants with another tag ignore each other, so the same test
/// run at the same time from another checkout on this shared machine (same domain id) never
/// meets this one. Cyclone reads a comma-separated list of configurations, later ones adding to
/// earlier ones.
inline void use_loopback_config() {
  const std::string uri = std::string(kLoopbackConfig) +
                          ",<CycloneDDS><Domain id=\"any\"><Discovery><Tag>dtmpc-test-" +
                          std::to_string(::getpid()) + "</Tag></Discovery></Domain></CycloneDDS>";
  setenv("CYCLONEDDS_URI", uri.c_str(), /*overwrite=*/1);
}

/// A directory of this test process for the files it and its children write
/// ("/tmp/dtmpc_dds_<pid>/", with the slash): the same test run from another checkout at the same
/// time writes elsewhere.
inline std::string scratch_dir() {
  const std::string dir = "/tmp/dtmpc_dds_" + std::to_string(::getpid()) + "/";
  std::filesystem::create_directories(dir);
  return dir;
}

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
