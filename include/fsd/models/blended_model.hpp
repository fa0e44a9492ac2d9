// SPDX-License-Identifier: MIT
#pragma once
// Kinematic model at low speed, dynamic model at high speed, linear blend in
// between (AMZ-style): the dynamic model is singular at standstill and the
// kinematic model ignores tyre slip, so each is used where it is valid.
#include <string>

#include "fsd/models/dynamic_bicycle.hpp"
#include "fsd/models/kinematic_bicycle.hpp"

namespace fsd {

struct BlendOptions {
  double kinematic_below_mps = 3.0;  ///< weight of the dynamic model is 0 below
  double dynamic_above_mps = 6.0;    ///< and 1 above

  bool valid(std::string* why = nullptr) const {
    if (!(kinematic_below_mps >= 0.0 && dynamic_above_mps > kinematic_below_mps)) {
      if (why) *why = "need 0 <= kinematic_below_mps < dynamic_above_mps";
      return false;
    }
    return true;
  }
};

template <typename T>
struct BlendedModel {
  using State = VehicleState<T>;
  using Input = VehicleInput<T>;

  VehicleParams params{};
  BlendOptions blend{};
  double kinematic_relaxation_s = 0.05;

  /// Weight of the dynamic model for body-frame speed vx, in [0, 1].
  T dynamic_weight(const T& vx) const {
    const T lo(blend.kinematic_below_mps), hi(blend.dynamic_above_mps);
    if (vx <= lo) return T(0);
    if (vx >= hi) return T(1);
    return (vx - lo) / (hi - lo);
  }

  State operator()(const State& x, const Input& u) const {
    const T w = dynamic_weight(x[kVx]);
    // Evaluate only the models that contribute: the dynamic model's slip angles
    // (and their Jet derivatives) are not defined at standstill.
    if (w <= T(0)) return KinematicBicycle<T>{params, kinematic_relaxation_s}(x, u);
    const State dyn = DynamicBicycle<T>{params}(x, u);
    if (w >= T(1)) return dyn;
    const State kin = KinematicBicycle<T>{params, kinematic_relaxation_s}(x, u);
    return kin + (dyn - kin) * w;
  }
};

using BlendedModeld = BlendedModel<double>;
using BlendedModelf = BlendedModel<float>;

}  // namespace fsd
