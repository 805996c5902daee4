#pragma once
// Counts heap allocations made through the global operator new / malloc-free C++ paths, for
// tests that prove a real-time path allocates nothing (Drake's LimitMalloc idea).
//
//   wavecue::test::AllocationCounter c;   // starts counting from here
//   for (...) step(...);
//   EXPECT_EQ(c.allocations(), 0u);
//
// Link the `wavecue_alloc_counter` object library into the test executable: it replaces the
// global operator new/delete family. Counts all threads.

#include <cstdint>

namespace wavecue::test {

std::uint64_t total_allocations() noexcept;

class AllocationCounter {
 public:
  AllocationCounter() noexcept : start_(total_allocations()) {}
  std::uint64_t allocations() const noexcept { return total_allocations() - start_; }
  void reset() noexcept { start_ = total_allocations(); }

 private:
  std::uint64_t start_;
};

}  // namespace wavecue::test
