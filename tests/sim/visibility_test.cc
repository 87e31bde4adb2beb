// The visible free distance of the simulated sensor (sim/sensor.h): its
// walk is bounded by the route it walks, not by the sensor range, so any
// finite range ends quickly (a walk bounded by the range would hang at 1e308;
// the loader also caps sensor.range_m at 10000 m, but the walk itself must
// not depend on that).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/sensor.h"
#include "dtmpc/sim/world.h"

namespace dtmpc {
namespace {

using nlohmann::json;

// A straight 100 m route along x from the origin, a crossing route 40 m
// upstream of its merge point at x = 50, and optionally a wall across the
// road at x = 70.
Scenario straight_road(double range_m, bool wall) {
  json doc = {{"name", "visibility"},
              {"routes",
               {{{"id", "main"},
                 {"speed_limit_mps", 10},
                 {"start", {{"x_m", 0}, {"y_m", 0}, {"heading_deg", 0}}},
                 {"segments", {{{"straight_m", 100}}}}},
                {{"id", "cross"},
                 {"speed_limit_mps", 10},
                 {"start", {{"x_m", 50}, {"y_m", -40}, {"heading_deg", 90}}},
                 {"segments", {{{"straight_m", 80}}}}}}},
              {"ego", {{"route", "main"}, {"s_m", 0}, {"speed_mps", 5}}},
              {"intersections",
               {{{"id", "x"},
                 {"type", "yield"},
                 {"crossing_route", "cross"},
                 {"ego_merge_s_m", 50},
                 {"crossing_merge_s_m", 40}}}},
              {"config", {{"sensor", {{"range_m", range_m}}}}}};
  if (wall)
    doc["occluders"] = {{{"id", "wall"}, {"polygon", {{70, -5}, {71, -5}, {71, 5}, {70, 5}}}}};
  return scenario_from_json(doc, {{"config", config_to_json(RunConfig{})}}, "visibility.json");
}

TEST(Visibility, AHugeRangeIsBoundedByTheRoute) {
  const Scenario scenario = straight_road(1e4, false);  // the loader's limit (limits.h)
  const World world(scenario);
  const Sensor sensor(scenario, scenario.config.sensor);
  const Route& main = *scenario.route("main").route;
  const Eigen::Vector2d eye(2.25, 0.0);
  // The whole mapped route ahead is visible: beyond its end nothing hidden
  // can come, so the walk reports max_m after at most length / step samples.
  EXPECT_EQ(sensor.visible_distance(main, 0.0, +1, 1e308, eye, world), 1e308);
  // Upstream on the crossing route: the 40 m to its start are mapped and free.
  const Route& cross = *scenario.route("cross").route;
  EXPECT_EQ(sensor.visible_distance(cross, 40.0, -1, 1e308, eye, world), 1e308);
  // A start beyond the end in the walking direction sees nothing mapped.
  EXPECT_EQ(sensor.visible_distance(main, 120.0, +1, 1e308, eye, world), 0.0);
  // The perception of the whole world finishes too.
  Sensor measuring(scenario, scenario.config.sensor);
  const EgoTruth ego{{0.0, 0.0, 0.0, 5.0}};
  const Perception p = measuring.sense(world, ego, 0.0);
  EXPECT_EQ(p.ego_visible_m, 1e4 + 1.0);
  ASSERT_EQ(p.crossing_visible_m.size(), 1u);
  EXPECT_EQ(p.crossing_visible_m[0], 1e4 + 1.0);
}

TEST(Visibility, OccludersAndTheRangeStillLimitIt) {
  const Eigen::Vector2d eye(2.25, 0.0);
  {
    const Scenario scenario = straight_road(1e4, true);
    const World world(scenario);
    const Sensor sensor(scenario, scenario.config.sensor);
    const Route& main = *scenario.route("main").route;
    // The wall's near face is at x = 70: the last free sample is 69.5 m.
    EXPECT_DOUBLE_EQ(sensor.visible_distance(main, 0.0, +1, 1e308, eye, world), 69.5);
  }
  {
    const Scenario scenario = straight_road(30.0, false);
    const World world(scenario);
    const Sensor sensor(scenario, scenario.config.sensor);
    const Route& main = *scenario.route("main").route;
    // Samples farther than 30 m from the eye are unseen: 32 m is the last.
    EXPECT_DOUBLE_EQ(sensor.visible_distance(main, 0.0, +1, 31.0, eye, world), 31.0);
    EXPECT_DOUBLE_EQ(sensor.visible_distance(main, 0.0, +1, 1e9, eye, world), 32.0);
    // Near the end (s = 90), the 10 mapped metres are all within range.
    EXPECT_EQ(sensor.visible_distance(main, 90.0, +1, 31.0, Eigen::Vector2d(92.25, 0), world),
              31.0);
  }
}

}  // namespace
}  // namespace dtmpc
