// SPDX-License-Identifier: MIT
#pragma once
// Which mapped cones the planner plans with. Venues have cones lying around outside the
// lane (layout files list them as class unknown); the stack maps them like any cone, but
// they must not become gates. A track cone is blue, yellow or orange, and a detector that
// reports colours recognises it in most of its sightings; a mapped cone the colour
// classifier never recognised, over all the sightings that mapped it, is not a track
// cone. A stack with a colour-blind detector keeps every cone (the planner then works on
// geometry alone).
#include <vector>

#include "fsd/core/cone.hpp"

namespace fsd::mission {

/// The cone has colour evidence: a classified sighting, or a known class.
inline bool colour_recognised(const Coned& c) noexcept {
  return c.belief.total() > 0.0f || c.color != ConeColor::unknown;
}

/// Removes the cones without colour evidence (in place, no allocation).
inline void drop_unrecognised_cones(std::vector<Coned>& cones) noexcept {
  std::erase_if(cones, [](const Coned& c) { return !colour_recognised(c); });
}

}  // namespace fsd::mission
