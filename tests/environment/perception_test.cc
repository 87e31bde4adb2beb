// Perception::IsValid: the check a decoder of received data (DDS, dashboard)
// runs before handing a Perception to the planner.

#include "dtmpc/environment/perception.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace dtmpc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Perception valid_perception() {
  Perception p;
  p.time_s = 1.5;
  p.ego_state = {0.0, 0.0, 0.1, 10.0};
  p.ego_visible_m = 80.0;
  p.crossing_visible_m = {12.0};
  PerceivedObject o;
  o.id = "car1";
  o.route = "road";
  o.group = "car1";
  o.x_m = 20.0;
  o.speed_mps = 5.0;
  o.covariance << 0.04, 0.01, 0.01, 0.09;
  o.existence_probability = 0.5;
  p.objects = {o, o};
  p.objects[1].id = "car2";
  return p;
}

std::string error_of(const Perception& p) {
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  return error;
}

TEST(Perception, DefaultAndTypicalPerceptionsAreValid) {
  std::string error;
  EXPECT_TRUE(Perception{}.IsValid(&error)) << error;
  EXPECT_TRUE(valid_perception().IsValid(&error)) << error;
  EXPECT_TRUE(valid_perception().IsValid(nullptr));
}

TEST(Perception, NamesTheFirstOffendingFieldAndTheReason) {
  Perception p = valid_perception();
  p.ego_state[3] = kNaN;
  EXPECT_EQ(error_of(p), "ego_state[3] must be finite, got nan");

  p = valid_perception();
  p.crossing_visible_m[0] = -1.0;
  EXPECT_EQ(error_of(p), "crossing_visible_m[0] must be finite and >= 0, got -1");

  p = valid_perception();
  p.objects[1].existence_probability = 1.5;
  EXPECT_EQ(error_of(p), "objects[1].existence_probability must lie in [0, 1], got 1.5");

  p = valid_perception();
  p.objects[0].sigma_speed_mps = -0.1;
  EXPECT_EQ(error_of(p), "objects[0].sigma_speed_mps must be finite and >= 0, got -0.1");

  p = valid_perception();
  p.objects[1].id = "car1";
  EXPECT_EQ(error_of(p), "objects[1].id 'car1' is not unique");

  p = valid_perception();
  p.objects[0].width_m = 0.0;
  EXPECT_EQ(error_of(p), "objects[0].width_m must be finite and > 0, got 0");
}

TEST(Perception, CovarianceMustBeSymmetricPositiveSemiDefinite) {
  Perception p = valid_perception();
  p.objects[0].covariance << 0.04, 0.02, 0.0, 0.09;
  EXPECT_NE(error_of(p).find("objects[0].covariance must be symmetric"), std::string::npos);

  p.objects[0].covariance << 0.04, 0.1, 0.1, 0.09;  // det = 0.0036 - 0.01 < 0
  EXPECT_NE(error_of(p).find("objects[0].covariance must be positive semi-definite"),
            std::string::npos);

  p.objects[0].covariance << 0.04, 0.06, 0.06, 0.09;  // rank one: det = 0
  std::string error;
  EXPECT_TRUE(p.IsValid(&error)) << error;

  p.objects[0].covariance(1, 1) = kNaN;
  EXPECT_EQ(error_of(p), "objects[0].covariance must be finite");
}

}  // namespace
}  // namespace dtmpc
