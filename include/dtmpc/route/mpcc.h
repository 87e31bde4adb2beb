#pragma once
// MPCC contouring errors (paper Section V-D, eq:mpcc_error).

#include <cmath>

#include "dtmpc/route/route.h"

namespace dtmpc {

template <typename T>
struct ContouringErrors {
  T e_lon;  ///< eq:mpcc_error_lon [m]
  T e_lat;  ///< eq:mpcc_error_lat [m]
};

/// eq:mpcc_error — contouring errors of the vehicle position (x, y) with respect
/// to the reference point r = (x_ref(s), y_ref(s), psi_ref(s)):
///   e_lon = -(x_ref - x) sin psi_ref + (y_ref - y) cos psi_ref
///   e_lat =  (x_ref - x) cos psi_ref + (y_ref - y) sin psi_ref.
/// Geometry, as printed: e_lon is the offset (p_ref - p) along the route
/// normal n = (-sin psi_ref, cos psi_ref), e_lat the offset along the tangent.
/// So the vehicle's lateral Frenet offset is d = -e_lon and its position along
/// the route is s - e_lat (to first order). dtmpc keeps the paper's formula
/// and names; configuration fields say which geometric offset they bound.
template <typename T>
ContouringErrors<T> mpcc_errors(const T& x, const T& y, const RoutePoint<T>& r) {
  const T dx = r.x - x;
  const T dy = r.y - y;
  return {-dx * r.sin_heading + dy * r.cos_heading, dx * r.cos_heading + dy * r.sin_heading};
}

}  // namespace dtmpc
