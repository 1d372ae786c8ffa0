#pragma once
// Heap-allocation counting for the tests of "no allocation inside a tick" (DESIGN.md §2).
// Linking the nsq_allocation_counter library into a test executable wraps glibc's allocator
// (malloc, calloc, realloc and the aligned family) for the whole executable: operator new,
// Eigen, FCL and Bullet's btAlignedAlloc all end there, so every heap allocation of the
// libraries as compiled is seen. Counting is on only inside allocations_during. Without glibc,
// or under a sanitizer (which owns malloc), nothing is counted: such tests skip themselves.

namespace nsq::test {

/// Whether this build counts allocations (glibc, no sanitizer).
bool allocation_counting_available();

/// Starts counting from zero; stop_counting_allocations() returns the count since.
void start_counting_allocations();
long stop_counting_allocations();

/// Heap allocations made (by any thread) while `body` runs; 0 when counting is unavailable.
template <typename Body>
long allocations_during(Body&& body) {
  start_counting_allocations();
  body();
  return stop_counting_allocations();
}

}  // namespace nsq::test

/// In a gtest test or fixture SetUp(): skip when this build cannot count allocations.
#define NSQ_SKIP_WITHOUT_ALLOCATION_COUNTING()                               \
  do {                                                                       \
    if (!::nsq::test::allocation_counting_available())                       \
      GTEST_SKIP() << "allocation counting needs glibc without a sanitizer"; \
  } while (false)
