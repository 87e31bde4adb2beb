#pragma once
// Prediction of perceived objects over the horizon and their projection on
// the ego route (eq:cartesian2frenet, eq:projection).

#include <vector>

#include "dtmpc/environment/perception.h"
#include "dtmpc/ocp/scene.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc {

/// Prediction along the object's route for support points i = 0..N
/// (t_i = i t_s): constant speed, or, when the object is decelerating
/// (`accel_mps2` < 0, e.g. from a tracker), constant deceleration until
/// standstill. The position covariance grows along the route:
/// sigma_lon(t)^2 = sigma_0^2 + (g t)^2 with g = PredictionConfig::sigma_growth_mps;
/// sigma_lat stays sigma_0. Each sample is projected on the ego route with
/// the previous sample's s as the branch hint; `follow` marks samples in the
/// ego lane ahead of the ego (`ego_s_m`) and roughly aligned with it, except
/// for a follower: a vehicle in the ego lane behind the ego at sample 0, or one
/// that enters the ego lane at a later sample i behind where the ego will be
/// at its current speed (ego_s_m + ego_speed_mps t_i). A follower is never a
/// lead, also where its prediction passes the ego's current position.
ObjectPrediction predict_object(const PerceivedObject& object, const Scenario& scenario,
                                double ego_s_m, int num_steps, double sample_time_s,
                                double accel_mps2 = 0.0, double ego_speed_mps = 0.0);

}  // namespace dtmpc
