// The format elements and shapes of both CommonRoad formats, on the small
// fixture files of tests/commonroad/fixtures/ (commonroad/document.h,
// occupancy.h, covering.h, import.h): 2018b speed limits, obstacle roles,
// uncertain states and occupancy sets; circle, polygon and shape-group
// obstacles and goals; several planning problems; a map without one; a lane
// change to the goal's lane.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "dtmpc/commonroad/covering.h"
#include "dtmpc/commonroad/document.h"
#include "dtmpc/commonroad/import.h"
#include "dtmpc/commonroad/occupancy.h"
#include "dtmpc/route/route.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/goal.h"

#include "commonroad_test_util.h"

namespace dtmpc::commonroad {
namespace {

using nlohmann::json;

std::string fixture(const std::string& name) {
  return std::string(DTMPC_COMMONROAD_FIXTURES) + "/" + name + ".xml";
}

bool any_contains(const std::vector<std::string>& lines, const std::string& text) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& l) { return l.find(text) != std::string::npos; });
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

const Obstacle& obstacle(const Document& d, const std::string& id) {
  for (const Obstacle& o : d.obstacles) {
    if (o.id == id) return o;
  }
  throw std::runtime_error("no obstacle " + id);
}

std::vector<const AgentSpec*> agents_of(const Scenario& s, const std::string& id) {
  std::vector<const AgentSpec*> out;
  for (const AgentSpec& a : s.agents) {
    if (a.id == id || a.id.rfind(id + ":", 0) == 0) out.push_back(&a);
  }
  return out;
}

// Whether p lies in the oriented rectangle (boundary included, 1 mm slack).
bool in_box(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double heading, double length,
            double width) {
  const Eigen::Vector2d d = p - c;
  const double along = d.x() * std::cos(heading) + d.y() * std::sin(heading);
  const double across = -d.x() * std::sin(heading) + d.y() * std::cos(heading);
  return std::abs(along) <= 0.5 * length + 1e-3 && std::abs(across) <= 0.5 * width + 1e-3;
}

std::string text_of(const std::string& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// --- 2018b -----------------------------------------------------------------

TEST(Format2018b, SpeedLimitsBecomeMaximumSpeedSignsOfTheirLanelets) {
  const Document d = read_document(fixture("2018b_obstacle_roles"));
  EXPECT_EQ(d.version, "2018b");
  ASSERT_EQ(d.lanelets.at("1").traffic_signs, std::vector<std::string>{"speedLimit:1"});
  EXPECT_DOUBLE_EQ(*d.signs.at("speedLimit:1").max_speed_mps, 13.89);
  EXPECT_DOUBLE_EQ(*d.signs.at("speedLimit:2").max_speed_mps, 22.22);
  EXPECT_TRUE(d.signs.at("speedLimit:2").from_speed_limit);
  // The ego's route (lanelets 1 -> 3) has the right lane's limit.
  const Scenario s = load_commonroad_scenario(fixture("2018b_obstacle_roles"), {}, {});
  EXPECT_DOUBLE_EQ(s.route(s.ego.route).speed_limit_mps, 13.89);
}

TEST(Format2018b, ObstacleRolesMakeStaticAndDynamicObstacles) {
  const Document d = read_document(fixture("2018b_obstacle_roles"));
  ASSERT_EQ(d.obstacles.size(), 2u);
  const Obstacle& parked = obstacle(d, "10");
  EXPECT_FALSE(parked.dynamic);
  EXPECT_EQ(parked.type, "parkedVehicle");
  EXPECT_DOUBLE_EQ(parked.initial.orientation_rad, 0.1);
  const Obstacle& car = obstacle(d, "11");
  EXPECT_TRUE(car.dynamic);
  EXPECT_EQ(car.type, "car");
  ASSERT_EQ(car.trajectory.size(), 5u);
  EXPECT_DOUBLE_EQ(car.trajectory.back().position.x(), 46.0);
  const Scenario s = load_commonroad_scenario(fixture("2018b_obstacle_roles"), {}, {});
  ASSERT_EQ(s.agents.size(), 2u);
  EXPECT_EQ(s.agents[0].behavior.kind, AgentBehavior::Kind::kStatic);
  EXPECT_NEAR(*s.agents[0].behavior.heading_rad, 0.1, 1e-12);
  const Eigen::Vector2d p =
      s.route(s.agents[0].route).route->frenet_to_cartesian(s.agents[0].s_m, s.agents[0].d_m);
  EXPECT_NEAR((p - Eigen::Vector2d(60, 1.75)).norm(), 0.0, 1e-6);
  EXPECT_EQ(s.agents[1].behavior.kind, AgentBehavior::Kind::kRecordedTrajectory);
  EXPECT_EQ(s.agents[1].behavior.trajectory.size(), 6u);
  EXPECT_DOUBLE_EQ(s.agents[1].length_m, 4.0);
}

TEST(Format2018b, ElementsOfTheOtherFormatAreErrorsWithTheirLine) {
  const std::string v2018b = text_of(fixture("2018b_obstacle_roles"));
  std::string doc = v2018b;
  doc.insert(doc.find("  <planningProblem"), "<dynamicObstacle id=\"99\"/>\n");
  ImportError e = testing::read_error(doc);
  EXPECT_NE(e.reason.find("unknown element <dynamicObstacle> in <commonRoad> of format 2018b"),
            std::string::npos)
      << e.what();
  EXPECT_GT(e.line, 3);
  // A 2020a file has no <obstacle> and no <speedLimit>.
  doc = v2018b;
  doc.replace(doc.find("\"2018b\""), 7, "\"2020a\"");
  e = testing::read_error(doc);
  EXPECT_NE(e.reason.find("unknown element <speedLimit> in <lanelet>"), std::string::npos)
      << e.what();
  // A role that is neither.
  doc = v2018b;
  doc.replace(doc.find("<role>static</role>"), 19, "<role>parked</role>");
  e = testing::read_error(doc);
  EXPECT_NE(e.reason.find("role \"parked\" (expected static or dynamic)"), std::string::npos);
  // An unknown obstacle type, as commonroad-io refuses it.
  doc = v2018b;
  doc.replace(doc.find("<type>car</type>"), 16, "<type>hovercraft</type>");
  e = testing::read_error(doc);
  EXPECT_NE(e.reason.find("unknown type \"hovercraft\""), std::string::npos) << e.what();
  // Another version.
  doc = v2018b;
  doc.replace(doc.find("\"2018b\""), 7, "\"2019a\"");
  e = testing::read_error(doc);
  EXPECT_EQ(e.line, 3);
  EXPECT_NE(e.reason.find("commonRoadVersion \"2019a\" is not supported"), std::string::npos);
}

TEST(Format2018b, UncertainStatesOccupyTheirEnclosingRectangle) {
  const Document d = read_document(fixture("2018b_uncertain_states"));
  const Obstacle& o = obstacle(d, "20");
  ASSERT_TRUE(o.initial.position_region);
  ASSERT_TRUE(o.initial.orientation_interval);
  ASSERT_TRUE(o.initial.velocity_interval);
  EXPECT_DOUBLE_EQ(o.initial.velocity_mps, 12.0);             // the interval's midpoint
  EXPECT_DOUBLE_EQ(o.initial.orientation_rad, 0.0);           // [-0.1, 0.1]
  EXPECT_EQ(o.initial.position, Eigen::Vector2d(40, -1.75));  // the region's centre
  // commonroad-io's enclosing rectangle: shape 4 x 2, region 0.6 x 0.4 turned
  // by 0.2 rad, half the orientation interval 0.1 rad.
  const double l_v = 4.0, w_v = 2.0, dpsi = 0.1;
  const double c = std::cos(0.2), s = std::sin(0.2);
  const double l_s = 0.6 * c + 0.4 * s, w_s = 0.6 * s + 0.4 * c;
  const double dl = std::min(dpsi, std::atan(w_v / l_v)), dw = std::min(dpsi, std::atan(l_v / w_v));
  const double L = l_s + l_v + std::abs((1 - std::cos(dl)) * l_v - std::sin(dl) * w_v);
  const double W = w_s + w_v + std::abs((1 - std::cos(dw)) * w_v - std::sin(dw) * l_v);
  const Regions occ = state_occupancy(o.shape, o.initial);
  ASSERT_EQ(occ.size(), 1u);
  const std::vector<Eigen::Vector2d> expected = rectangle_corners(L, W, {40, -1.75}, 0.0);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_NEAR((occ[0].vertices[i] - expected[i]).norm(), 0, 1e-9);
  // The agent is the largest of them, with a warning naming the shape.
  const Scenario sc = load_commonroad_scenario(fixture("2018b_uncertain_states"), {}, {});
  ASSERT_EQ(sc.agents.size(), 1u);
  EXPECT_NEAR(sc.agents[0].length_m, L, 1e-9);
  EXPECT_NEAR(sc.agents[0].width_m, W, 1e-9);
  EXPECT_TRUE(any_contains(sc.commonroad->import_warnings,
                           "2018b_uncertain_states.xml:34: obstacle 20 has uncertain states"))
      << joined(sc.commonroad->import_warnings);
}

TEST(Format2018b, OccupancySetsAreReadAndReplayedAsTheirBoxes) {
  const Document d = read_document(fixture("2018b_occupancy_set"));
  const Obstacle& o = obstacle(d, "30");
  ASSERT_EQ(o.occupancies.size(), 3u);
  EXPECT_EQ(o.occupancies[2].first_step, 3);
  EXPECT_EQ(o.occupancies[2].last_step, 5);
  // Where commonroad_dc has it: the initial state, then each occupancy; none after.
  ASSERT_TRUE(occupancy_at(o, 0));
  EXPECT_NEAR(occupancy_at(o, 2)->front().vertices[0].x(), 55.0, 1e-12);  // 52 + 6 / 2
  EXPECT_NEAR(occupancy_at(o, 4)->front().vertices[0].x(), 58.0, 1e-12);  // 54 + 8 / 2
  EXPECT_FALSE(occupancy_at(o, 6));
  const Scenario s = load_commonroad_scenario(fixture("2018b_occupancy_set"), {}, {});
  ASSERT_EQ(s.agents.size(), 1u);
  const AgentSpec& a = s.agents[0];
  EXPECT_DOUBLE_EQ(a.length_m, 8.0);  // the largest box
  EXPECT_DOUBLE_EQ(a.width_m, 2.6);
  ASSERT_EQ(a.behavior.trajectory.size(), 5u);  // steps 0, 1, 2, 3 and 5
  EXPECT_NEAR(a.behavior.trajectory.back().t_s, 0.5, 1e-12);
  EXPECT_NEAR(a.behavior.trajectory.back().x_m, 54.0, 1e-9);
  EXPECT_TRUE(any_contains(s.commonroad->import_warnings, "predicted as an occupancy set"));
}

// --- shapes ------------------------------------------------------------------

TEST(Shapes, ACircleIsTheSquareAroundIt) {
  Region c;
  c.kind = Region::Kind::kCircle;
  c.center = {3, 4};
  c.radius_m = 0.5;
  const Cover cover = cover_region(c);
  ASSERT_EQ(cover.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(cover.boxes[0].length_m, 1.0);
  EXPECT_DOUBLE_EQ(cover.boxes[0].width_m, 1.0);
  EXPECT_NEAR(cover.max_excess_m, (std::sqrt(2.0) - 1.0) * 0.5, 1e-12);
}

TEST(Shapes, ABoundingBoxIsTheSmallestRectangleAroundThePoints) {
  // A rectangle turned by 30 degrees: its own box.
  const std::vector<Eigen::Vector2d> r = rectangle_corners(5, 2, {1, 2}, std::numbers::pi / 6);
  const Box b = bounding_box(r);
  EXPECT_NEAR(b.length_m, 5.0, 1e-9);
  EXPECT_NEAR(b.width_m, 2.0, 1e-9);
  EXPECT_NEAR((b.center - Eigen::Vector2d(1, 2)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(std::sin(b.heading_rad - std::numbers::pi / 6), 0.0, 1e-9);
}

TEST(Shapes, ObstacleShapesAreCoveredConservatively) {
  const Document d = read_document(fixture("obstacle_shapes"));
  const Scenario s = load_commonroad_scenario(fixture("obstacle_shapes"), {}, {});
  const auto& w = s.commonroad->import_warnings;
  // Every vertex of every obstacle near the road lies in one of its boxes.
  for (const char* id : {"40", "41", "43", "44"}) {
    SCOPED_TRACE(id);
    const Obstacle& o = obstacle(d, id);
    const std::vector<const AgentSpec*> boxes = agents_of(s, id);
    ASSERT_FALSE(boxes.empty());
    for (const Region& r : state_occupancy(o.shape, o.initial)) {
      std::vector<Eigen::Vector2d> pts = r.vertices;
      if (r.kind == Region::Kind::kCircle) {
        for (int k = 0; k < 16; ++k) {
          const double a = 2 * std::numbers::pi * k / 16;
          pts.push_back(r.center + r.radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
        }
      }
      for (const Eigen::Vector2d& p : pts) {
        const bool covered = std::any_of(boxes.begin(), boxes.end(), [&](const AgentSpec* a) {
          const Eigen::Vector2d c = s.route(a->route).route->frenet_to_cartesian(a->s_m, a->d_m);
          return in_box(p, c, *a->behavior.heading_rad, a->length_m, a->width_m);
        });
        EXPECT_TRUE(covered) << p.transpose();
      }
    }
  }
  // The circle: one square of side 2 r; the pentagon: one box; the thin
  // median strip (30 m x 0.4 m): slices of at most 4 m; the shape group: one
  // box per primitive, one hypothesis group.
  EXPECT_EQ(agents_of(s, "40").size(), 1u);
  EXPECT_DOUBLE_EQ(agents_of(s, "40")[0]->length_m, 1.0);
  EXPECT_EQ(agents_of(s, "41").size(), 1u);
  EXPECT_EQ(agents_of(s, "43").size(), 8u);
  for (const AgentSpec* a : agents_of(s, "43")) EXPECT_LE(a->length_m, kStripLengthM + 1e-9);
  ASSERT_EQ(agents_of(s, "44").size(), 3u);
  for (const AgentSpec* a : agents_of(s, "44")) EXPECT_EQ(a->group, "obstacle:44");
  EXPECT_TRUE(any_contains(w,
                           "static obstacle 44 (constructionZone, a shape group of 2 "
                           "rectangles, 1 circle) is covered by 3 boxes"))
      << joined(w);
  // The building beside the road (40 m x 10 m): strips along its boundary,
  // those within 10 m of the ego route kept.
  const std::vector<const AgentSpec*> building = agents_of(s, "42");
  ASSERT_FALSE(building.empty());
  for (const AgentSpec* a : building) EXPECT_DOUBLE_EQ(a->width_m, kStripDepthM);
  EXPECT_TRUE(any_contains(w, "its interior is left out (strips along its boundary)")) << joined(w);
  // The building 60 m away: left out, not silently.
  EXPECT_TRUE(agents_of(s, "45").empty());
  EXPECT_TRUE(any_contains(w,
                           "static obstacle 45 (building, 1 polygon) lies farther than 10 m "
                           "from the ego route"))
      << joined(w);
  // The pedestrian (a circle) walks as its square.
  ASSERT_EQ(agents_of(s, "46").size(), 1u);
  EXPECT_DOUBLE_EQ(agents_of(s, "46")[0]->length_m, 0.7);
  EXPECT_EQ(agents_of(s, "46")[0]->behavior.trajectory.size(), 6u);
}

TEST(Shapes, PlacementFollowsCommonRoadIo) {
  // A rectangle's centre offset is not turned by the state's orientation; a
  // polygon turns about its centroid.
  ShapePart r;
  r.length_m = 2;
  r.width_m = 1;
  r.center = {1, 0};
  Regions placed_r = placed({r}, {10, 0}, std::numbers::pi / 2);
  const Box b = bounding_box(placed_r[0].vertices);
  EXPECT_NEAR((b.center - Eigen::Vector2d(11, 0)).norm(), 0.0, 1e-9);
  ShapePart p;
  p.kind = ShapePart::Kind::kPolygon;
  p.vertices = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  const Regions placed_p = placed({p}, {5, 5}, std::numbers::pi);
  EXPECT_NEAR((polygon_centroid(placed_p[0].vertices) - Eigen::Vector2d(6, 5.5)).norm(), 0, 1e-9);
}

// --- goals and planning problems --------------------------------------------

TEST(Goals, CirclePolygonAndShapeGroupGoalsAndTheFirstPlanningProblemByDefault) {
  const std::string file = fixture("goal_shapes_planning_problems");
  const ImportResult first = import_commonroad(file);
  EXPECT_EQ(first.scenario["commonroad"]["planning_problem_id"], "100");
  EXPECT_TRUE(
      any_contains(first.warnings, "3 planning problems (100, 101, 102): solving the first"));
  const json& circle = first.scenario["goal"]["states"][0];
  ASSERT_TRUE(circle.contains("circles"));
  EXPECT_EQ(circle["circles"][0]["radius_m"], 3.0);
  ImportOptions o;
  o.planning_problem_id = "101";
  const Scenario poly = load_commonroad_scenario(file, o, {});
  ASSERT_EQ(poly.goal->states.size(), 1u);
  ASSERT_EQ(poly.goal->states[0].polygons.size(), 1u);
  EXPECT_EQ(poly.goal->states[0].polygons[0].size(), 4u);
  // The goal is in the left lane: the route changes lanes to reach it.
  EXPECT_NEAR(poly.route(poly.ego.route).route->vertices().back().y(), 1.75, 1e-6);
  o.planning_problem_id = "102";
  const Scenario group = load_commonroad_scenario(file, o, {});
  EXPECT_EQ(group.goal->states[0].polygons.size(), 1u);  // the rectangle
  EXPECT_EQ(group.goal->states[0].circles.size(), 1u);   // and the circle: their union
  auto met = [&](double x, double y) { return goal_met(*group.goal, EgoSample{1.0, x, y, 0, 10}); };
  EXPECT_TRUE(met(180, 1.75));
  EXPECT_TRUE(met(150, -1.75));
  EXPECT_FALSE(met(165, 0));
}

TEST(Goals, AMapWithoutAPlanningProblemIsRefusedWithTheFileAndLine) {
  const Document d = read_document(fixture("map_without_planning_problem"));
  EXPECT_TRUE(d.planning_problems.empty());
  try {
    import_document(d);
    FAIL() << "expected an ImportError";
  } catch (const ImportError& e) {
    EXPECT_EQ(e.line, 3);  // <commonRoad>
    EXPECT_NE(std::string(e.what()).find("map_without_planning_problem.xml:3: the file has no "
                                         "<planningProblem>: it is a map without a task"),
              std::string::npos)
        << e.what();
  }
}

// --- the route ----------------------------------------------------------------

TEST(Route, AGoalInTheNeighbouringLaneChangesLanesOnceAndSmoothly) {
  const Scenario s = load_commonroad_scenario(fixture("lane_change_route"), {}, {});
  const Route& r = *s.route(s.ego.route).route;
  // Starts at the ego (x = 10, right lane), ends on the left lane's centre.
  const Eigen::Vector2d start = r.frenet_to_cartesian(s.ego.s_m, 0.0);
  EXPECT_NEAR(start.y(), -1.75, 1e-6);
  EXPECT_NEAR(start.x(), 10.0, 1e-6);
  EXPECT_NEAR(r.vertices().back().y(), 1.75, 1e-6);
  // Smooth: the heading never turns by more than 0.25 rad and the curvature
  // stays below 0.02 1/m (a 40 m change of 3.5 m: about 0.015 1/m at most).
  double max_heading = 0.0, max_curvature = 0.0;
  for (double t = 0.0; t <= r.length(); t += 0.5) {
    max_heading = std::max(max_heading, std::abs(r.heading(t)));
    max_curvature = std::max(max_curvature, std::abs(r.curvature(t)));
  }
  EXPECT_LT(max_heading, 0.25);
  EXPECT_LT(max_curvature, 0.02);
  // The corridor keeps the ego in its 3.5 m lanes: 1.75 - 1.674 / 2 - 0.15 m.
  EXPECT_NEAR(s.config.ocp.corridor_half_width_m,
              1.75 - 0.5 * kFordEscort.width_m - kCorridorMarginM, 1e-9);
  // One lane change: the route is in the left lane from x = 60 m on (the
  // change is made in the first section, where the ego is).
  const FrenetPoint f = r.cartesian_to_frenet(60.0, 1.75);
  EXPECT_NEAR(r.frenet_to_cartesian(f.s, 0.0).y(), 1.75, 0.05);
}

}  // namespace
}  // namespace dtmpc::commonroad
