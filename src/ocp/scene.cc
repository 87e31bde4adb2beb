#include "dtmpc/ocp/scene.h"

#include <algorithm>
#include <cmath>

#include "dtmpc/uncertainty/projection.h"

namespace dtmpc {

EllipseObstacle occupancy_ellipse(const ObjectPrediction& object,
                                  const ObjectPrediction::Sample& sample, double quantile) {
  const double c = std::cos(sample.heading_rad);
  const double s = std::sin(sample.heading_rad);
  const double sigma_along = std::sqrt(std::max(0.0, projected_variance(c, s, sample.covariance)));
  const double sigma_across =
      std::sqrt(std::max(0.0, projected_variance(-s, c, sample.covariance)));
  EllipseObstacle e;
  e.x_m = sample.x_m;
  e.y_m = sample.y_m;
  e.heading_rad = sample.heading_rad;
  e.semi_major_m = std::sqrt(2.0) * 0.5 * object.length_m + quantile * sigma_along;
  e.semi_minor_m = std::sqrt(2.0) * 0.5 * object.width_m + quantile * sigma_across;
  return e;
}

}  // namespace dtmpc
