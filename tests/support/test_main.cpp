// The test programs' main: GoogleTest's, with the binary's memory policy, so that the
// suites run the engine as `drift` does.
#include <gtest/gtest.h>

#include "engine/core/memory_policy.hpp"

int main(int argc, char** argv) {
  drift::keep_freed_memory_for_reuse();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
