// ObjectTracker: the acceleration estimate is the least-squares slope of the
// speeds of the last second, and the position filter follows a
// constant-speed object exactly and moves by the gain towards a jump.

#include "dtmpc/planner/object_tracking.h"

#include <cmath>

#include <gtest/gtest.h>

namespace dtmpc {
namespace {

TEST(ObjectTrackerAcceleration, IsTheSlopeOfLinearSpeedsOverTheLastSecond) {
  ObjectTracker t;
  EXPECT_EQ(t.acceleration("a", 0.0, 10.0), 0.0);  // one sample
  EXPECT_EQ(t.acceleration("a", 0.1, 9.8), 0.0);   // two
  for (int i = 2; i <= 30; ++i) {
    const double time = 0.1 * i;
    EXPECT_NEAR(t.acceleration("a", time, 10.0 - 2.0 * time), -2.0, 1e-9) << time;
  }
  // A different id has its own history.
  EXPECT_EQ(t.acceleration("b", 3.0, 5.0), 0.0);
}

TEST(ObjectTrackerAcceleration, ForgetsSpeedsOlderThanOneSecond) {
  ObjectTracker t;
  // Constant speed for 2 s, then a steady -3 m/s^2: once the constant part
  // has left the one-second window the slope is exact again.
  double time = 0.0, v = 10.0;
  for (; time < 2.0 - 1e-9; time += 0.1) t.acceleration("a", time, v);
  double a = 0.0;
  for (int i = 0; i <= 11; ++i, time += 0.1, v -= 0.3) a = t.acceleration("a", time, v);
  EXPECT_NEAR(a, -3.0, 1e-9);
}

TEST(ObjectTrackerAcceleration, RestartsWhenTimeGoesBack) {
  ObjectTracker t;
  for (int i = 0; i < 5; ++i) t.acceleration("a", 0.1 * i, 10.0 - i);
  EXPECT_EQ(t.acceleration("a", 0.0, 3.0), 0.0);  // history cleared: one sample
}

PerceivedObject object_at(double x, double y, double s, double speed, double heading) {
  PerceivedObject p;
  p.id = "o";
  p.x_m = x;
  p.y_m = y;
  p.s_on_route_m = s;
  p.speed_mps = speed;
  p.heading_rad = heading;
  return p;
}

TEST(ObjectTrackerPosition, FollowsAConstantSpeedObjectExactly) {
  ObjectTracker t;
  const double heading = 0.3, v = 8.0;
  for (int i = 0; i < 20; ++i) {
    const double time = 0.2 * i, d = v * time;
    const PerceivedObject m =
        object_at(1.0 + d * std::cos(heading), 2.0 + d * std::sin(heading), 5.0 + d, v, heading);
    const PerceivedObject p = t.smooth_position(m, time);
    EXPECT_NEAR(p.x_m, m.x_m, 1e-9) << i;
    EXPECT_NEAR(p.y_m, m.y_m, 1e-9) << i;
    EXPECT_NEAR(p.s_on_route_m, m.s_on_route_m, 1e-9) << i;
  }
}

TEST(ObjectTrackerPosition, MovesByTheGainTowardsAJumpAndRestartsAfterAGap) {
  ObjectTracker t;
  t.smooth_position(object_at(0.0, 0.0, 0.0, 0.0, 0.0), 0.0);
  const PerceivedObject p = t.smooth_position(object_at(1.0, -2.0, 1.0, 0.0, 0.0), 0.2);
  EXPECT_NEAR(p.x_m, 0.3, 1e-12);
  EXPECT_NEAR(p.y_m, -0.6, 1e-12);
  EXPECT_NEAR(p.s_on_route_m, 0.3, 1e-12);
  // More than 1 s without a measurement: the new one is taken as it is.
  const PerceivedObject q = t.smooth_position(object_at(4.0, 4.0, 4.0, 0.0, 0.0), 1.5);
  EXPECT_EQ(q.x_m, 4.0);
  EXPECT_EQ(q.y_m, 4.0);
  EXPECT_EQ(q.s_on_route_m, 4.0);
}

}  // namespace
}  // namespace dtmpc
