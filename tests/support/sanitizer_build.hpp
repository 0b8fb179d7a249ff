#pragma once
// Which sanitizer this test binary is built with, for the few checks that read resident
// memory and the sample sizes of the slowest statistical tests. AddressSanitizer keeps freed
// memory in its quarantine (up to 256 MB), and ThreadSanitizer keeps shadow memory beside
// every byte the program touches (its docs give 5-10 x), so the process's RSS means
// something else there.
#if defined(__SANITIZE_ADDRESS__)
#define DRIFT_UNDER_ASAN 1
#endif
#if defined(__SANITIZE_THREAD__)
#define DRIFT_UNDER_TSAN 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DRIFT_UNDER_ASAN 1
#endif
#if __has_feature(thread_sanitizer)
#define DRIFT_UNDER_TSAN 1
#endif
#endif

#include <cstddef>

namespace drift::test {

// A bound on resident-memory growth as it reads in this build: ThreadSanitizer's shadow
// multiplies it (its lower figure, 5 x); AddressSanitizer's redzones about double the heap
// and its quarantine keeps up to 256 MB of freed memory besides.
constexpr std::size_t rss_allowance(std::size_t bound) {
#if defined(DRIFT_UNDER_TSAN)
  return 5 * bound;
#elif defined(DRIFT_UNDER_ASAN)
  return 2 * bound + (std::size_t{256} << 20);
#else
  return bound;
#endif
}

// Whether this build runs under a sanitizer, for the sizes a test picks in it.
#if defined(DRIFT_UNDER_ASAN) || defined(DRIFT_UNDER_TSAN)
inline constexpr bool kUnderSanitizer = true;
#else
inline constexpr bool kUnderSanitizer = false;
#endif

// How many of a statistical test's samples to draw in this build: all of them in release,
// where the statistics are checked; a quarter under a sanitizer, whose run is there for
// memory and undefined behaviour on the same code paths, at 3-10 x the time a sample.
constexpr int samples(int release) { return kUnderSanitizer ? (release + 3) / 4 : release; }

}  // namespace drift::test
