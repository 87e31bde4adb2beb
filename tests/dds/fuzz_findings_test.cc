// Samples found by the libFuzzer target tests/fuzz/fuzz_dds_samples.cc that a decoder accepted
// although the planner could not use them; each is now refused with the field and the reason.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "dtmpc/dds/adapter.h"

namespace dtmpc::dds {
namespace {

// Every component finite, but the squared norm overflows to +inf: the yaw came out NaN and the
// Odometry sample was accepted with psi = NaN.
TEST(FuzzFindings, OdometryQuaternionWhoseNormOverflowsIsRefused) {
  OwnedSample<msg::Odometry> m;
  m->pose.pose.orientation = {1e200, 0.0, 0.0, 1e200};
  EgoMeasurement out;
  std::string error;
  EXPECT_FALSE(decode(*m, &out, &error));
  EXPECT_NE(error.find("pose.pose.orientation"), std::string::npos) << error;
  EXPECT_NE(error.find("finite norm"), std::string::npos) << error;

  // A large but representable quaternion still gives its yaw.
  const double yaw = 0.3;
  m->pose.pose.orientation = {0.0, 0.0, 1e150 * std::sin(yaw / 2), 1e150 * std::cos(yaw / 2)};
  ASSERT_TRUE(decode(*m, &out, &error)) << error;
  EXPECT_NEAR(out.state[2], yaw, 1e-12);
}

}  // namespace
}  // namespace dtmpc::dds
