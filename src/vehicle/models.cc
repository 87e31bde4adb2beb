#include "dtmpc/vehicle/models.h"

namespace dtmpc {

void LinearKinematicBicycle::linearize(const double* x_r, const double* u_r) {
  using J = ceres::Jet<double, 6>;
  KinematicBicycle base{params};
  J x[4], u[2], xdot[4];
  for (int i = 0; i < 4; ++i) x[i] = J(x_r[i], i);
  for (int i = 0; i < 2; ++i) u[i] = J(u_r[i], 4 + i);
  base(x, u, xdot);
  const J lat = base.lateral_acceleration(x, u);
  for (int i = 0; i < 4; ++i) x_ref[i] = x_r[i];
  for (int i = 0; i < 2; ++i) u_ref[i] = u_r[i];
  for (int r = 0; r < 4; ++r) {
    g_ref[r] = xdot[r].a;
    for (int c = 0; c < 4; ++c) A(r, c) = xdot[r].v[c];
    for (int c = 0; c < 2; ++c) B(r, c) = xdot[r].v[4 + c];
  }
  lat_ref = lat.a;
  for (int c = 0; c < 6; ++c) lat_jacobian[c] = lat.v[c];
}

}  // namespace dtmpc
