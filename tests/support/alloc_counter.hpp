// SPDX-License-Identifier: MIT
#pragma once
// Counts heap allocations made by the current thread, to prove hot loops are
// allocation-free:
//   fsd::testing::AllocationCounter counter;
//   hot_loop();
//   EXPECT_EQ(counter.count(), 0u);
#include <cstddef>

namespace fsd::testing {

std::size_t thread_allocation_count() noexcept;

class AllocationCounter {
 public:
  AllocationCounter() noexcept : start_(thread_allocation_count()) {}
  std::size_t count() const noexcept { return thread_allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace fsd::testing
