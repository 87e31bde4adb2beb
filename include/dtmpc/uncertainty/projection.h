#pragma once
// Projection of a bivariate Gaussian onto a direction (paper Section IV-A).

#include <Eigen/Core>

#include "dtmpc/core/scalar.h"

namespace dtmpc {

/// eq:projection — variance of a zero-mean bivariate Gaussian with covariance
/// `sigma` [m^2] projected onto the unit direction `u` = (u_x, u_y):
///   sigma_u^2 = lambda_u(Sigma) = u Sigma u^T   [m^2].
/// `u` is expected to have unit length (not checked, so that Jet-valued
/// directions, e.g. a heading that is a decision variable, stay cheap).
template <typename T>
T projected_variance(const T& u_x, const T& u_y, const Eigen::Matrix2d& sigma) {
  return u_x * u_x * sigma(0, 0) + constant<T>(2.0) * u_x * u_y * sigma(0, 1) +
         u_y * u_y * sigma(1, 1);
}

}  // namespace dtmpc
