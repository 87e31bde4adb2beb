#pragma once
// Shared set-up of the tests that open Cyclone DDS participants: the loopback configuration as
// CYCLONEDDS_URI (the interop notes' settings, src/dds/cyclonedds-loopback.xml) with a discovery
// tag of the test process, and a domain id of the test's own from 100-199 (tests/dds/CMakeLists.txt
// lists who has which), so tests running in parallel never meet; and the first perception of a
// scenario, what a vehicle publishing it would send first.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "dtmpc/dds/entities.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/sensor.h"
#include "dtmpc/sim/world.h"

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

/// The scenario's perception at t = 0: its sensor's view of its world with the ego at its start
/// (on its route's centre line, at its initial speed), as the simulator senses it first.
inline Perception first_perception(const Scenario& scenario) {
  World world(scenario);
  Sensor sensor(scenario, scenario.config.sensor);
  EgoTruth ego;
  const Route& route = *scenario.route(scenario.ego.route).route;
  const Eigen::Vector2d p = route.frenet_to_cartesian(scenario.ego.s_m, 0.0);
  ego.state = {p.x(), p.y(), route.heading(scenario.ego.s_m), scenario.ego.speed_mps};
  return sensor.sense(world, ego, scenario.ego.s_m);
}

}  // namespace dtmpc::dds::testing
