// SPDX-License-Identifier: MIT
#pragma once
// Simplified Pacejka lateral tyre force.
#include <cmath>

#include "fsd/models/vehicle_params.hpp"

namespace fsd {

/// Lateral force [N] for slip angle `alpha` [rad] and normal load `fz` [N].
template <typename T>
T pacejka_lateral_force(const TireCoefficients& c, double friction_scale, const T& alpha,
                        const T& fz) {
  using std::atan;
  using std::sin;
  const T B(c.B), C(c.C), D(c.D), E(c.E);
  const T ba = B * alpha;
  return T(friction_scale) * D * fz * sin(C * atan(ba - E * (ba - atan(ba))));
}

}  // namespace fsd
