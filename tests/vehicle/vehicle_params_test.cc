// Vehicle parameter validation (dtmpc/vehicle/vehicle_params.h).

#include "dtmpc/vehicle/vehicle_params.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace dtmpc {
namespace {

TEST(VehicleParams, DefaultsAreValid) {
  const VehicleParams p;
  std::string error = "untouched";
  EXPECT_TRUE(p.IsValid(&error));
  EXPECT_TRUE(p.IsValid(nullptr));
  EXPECT_DOUBLE_EQ(p.wheelbase_m(), 2.7);
}

// Every positive field, by name and member pointer.
struct Field {
  const char* name;
  double VehicleParams::*member;
};
constexpr Field kFields[] = {
    {"length_m", &VehicleParams::length_m},
    {"width_m", &VehicleParams::width_m},
    {"lf_m", &VehicleParams::lf_m},
    {"lr_m", &VehicleParams::lr_m},
    {"mass_kg", &VehicleParams::mass_kg},
    {"yaw_inertia_kgm2", &VehicleParams::yaw_inertia_kgm2},
    {"cornering_stiffness_front_npr", &VehicleParams::cornering_stiffness_front_npr},
    {"cornering_stiffness_rear_npr", &VehicleParams::cornering_stiffness_rear_npr},
    {"max_steer_rad", &VehicleParams::max_steer_rad},
    {"dynamic_speed_floor_mps", &VehicleParams::dynamic_speed_floor_mps},
};

TEST(VehicleParams, RejectsNegativeZeroNanAndInfiniteFieldsAndNamesThem) {
  for (const Field& f : kFields) {
    for (double bad : {-1.0, 0.0, std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity()}) {
      VehicleParams p;
      p.*f.member = bad;
      std::string error;
      EXPECT_FALSE(p.IsValid(&error)) << f.name << " = " << bad;
      EXPECT_EQ(error.rfind(f.name, 0), 0u) << "error '" << error << "' for " << f.name;
      EXPECT_FALSE(p.IsValid(nullptr));
    }
  }
}

TEST(VehicleParams, RejectsSteeringLimitAtTheTangentSingularity) {
  VehicleParams p;
  p.max_steer_rad = 1.5;
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("max_steer_rad"), std::string::npos);
  p.max_steer_rad = 1.4;
  EXPECT_TRUE(p.IsValid(&error));
}

}  // namespace
}  // namespace dtmpc
