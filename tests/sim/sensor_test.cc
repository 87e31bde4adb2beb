// The simulated sensor produces the environment model (environment/perception.h)
// from the ground truth and keeps the truth link on its own side.

#include "dtmpc/sim/sensor.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/world.h"

namespace dtmpc {
namespace {

EgoTruth ego_at_start(const Scenario& scenario) {
  const Route& route = *scenario.route(scenario.ego.route).route;
  const Eigen::Vector2d p = route.frenet_to_cartesian(scenario.ego.s_m, scenario.ego.d_m);
  return EgoTruth{{p.x(), p.y(), route.heading(scenario.ego.s_m), scenario.ego.speed_mps}};
}

class SensorOnScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(SensorOnScenario, MeasuresEveryVisibleAgentIntoAValidPerceptionWithItsTruthLink) {
  const Scenario scenario = load_scenario(GetParam());
  const World world(scenario);
  Sensor sensor(scenario, scenario.config.sensor);
  const Perception p = sensor.sense(world, ego_at_start(scenario), scenario.ego.s_m);
  std::string error;
  EXPECT_TRUE(p.IsValid(&error)) << error;
  EXPECT_EQ(p.ego_state.size(), 4u);
  EXPECT_EQ(p.crossing_visible_m.size(), scenario.intersections.size());
  EXPECT_LE(p.ego_visible_m, scenario.config.sensor.range_m + 1.0);
  ASSERT_EQ(sensor.object_agents().size(), p.objects.size());
  for (size_t i = 0; i < p.objects.size(); ++i) {
    const int agent = sensor.object_agents()[i];
    ASSERT_GE(agent, 0);
    ASSERT_LT(agent, world.num_agents());
    const AgentSpec& spec = world.spec(agent);
    EXPECT_EQ(p.objects[i].id, spec.id);
    EXPECT_EQ(p.objects[i].route, spec.route);
    EXPECT_EQ(p.objects[i].group, spec.group.empty() ? spec.id : spec.group);
    EXPECT_EQ(p.objects[i].existence_probability, spec.existence_probability);
    EXPECT_NEAR(p.objects[i].x_m, world.agent_position(agent).x(),
                6.0 * scenario.config.sensor.sigma_position_m);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, SensorOnScenario,
                         ::testing::Values("phantom_cleared", "phantom_persistent", "follow_drive",
                                           "s_shape_two_groups", "corner_180_two_groups",
                                           "limited_fov_intersection",
                                           "t_intersection_rule_violation"));

TEST(Sensor, AResolvedPhantomDisappearsFromThePerceptionAndFromTheTruthLink) {
  const Scenario scenario = load_scenario("phantom_cleared");
  World world(scenario);
  Sensor sensor(scenario, scenario.config.sensor);
  const EgoTruth ego = ego_at_start(scenario);
  const Perception before = sensor.sense(world, ego, scenario.ego.s_m);
  ASSERT_EQ(before.objects.size(), 1u);
  EXPECT_EQ(before.objects[0].id, "phantom");
  EXPECT_DOUBLE_EQ(before.objects[0].existence_probability, 0.5);
  EXPECT_EQ(sensor.object_agents(), std::vector<int>{0});
  while (world.time_s() < 0.35) world.step(0.05, scenario.ego.s_m);
  const Perception after = sensor.sense(world, ego, scenario.ego.s_m);
  EXPECT_TRUE(after.objects.empty());
  EXPECT_TRUE(sensor.object_agents().empty());
}

}  // namespace
}  // namespace dtmpc
