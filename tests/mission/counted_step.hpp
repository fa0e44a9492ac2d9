// SPDX-License-Identifier: MIT
#pragma once
// The allocation tests' probe: one AutonomousSystem::step() with the heap allocations
// counted around that call alone (not the simulator's or the driver glue's).
#include <cstddef>

#include "alloc_counter.hpp"
#include "fsd/mission/autonomous_system.hpp"

namespace fsd::mission {

inline StackOutput counted_step(AutonomousSystem& s, const StackInput& in, std::size_t& allocations) {
  testing::AllocationCounter counter;
  StackOutput out = s.step(in);
  allocations = counter.count();
  return out;
}

}  // namespace fsd::mission
