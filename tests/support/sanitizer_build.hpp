#pragma once
// Which sanitizer this test binary is built with, for the few checks that read resident
// memory: AddressSanitizer keeps freed memory in its quarantine (up to 256 MB), and
// ThreadSanitizer keeps shadow memory beside every byte the program touches (its docs give
// 5-10 x), so the process's RSS means something else there.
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
