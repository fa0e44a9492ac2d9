// SPDX-License-Identifier: MIT
#pragma once
// A cone of class `c` at (x, y), the one-liner the geometry tests build layouts from.
#include "fsd/core/cone.hpp"

namespace fsd::testing {

inline Coned cone_at(double x, double y, ConeColor c) {
  Coned k;
  k.position = {x, y};
  k.color = c;
  return k;
}

}  // namespace fsd::testing
