// read_file against a file another writer keeps replacing (write_file_atomically: a write
// under a temporary name, renamed into place), as replicas sharing a data folder do with
// job files: every read is one whole version, never a torn mix of one's size and another's
// bytes.
#include "engine/core/file_io.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>

#include "engine/core/engine_error.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift {
namespace {

TEST(FileIo, AReadWhileTheFileIsReplacedGetsOneWholeVersion) {
  const test::ScopedDir dir("file_io");
  const std::string path = dir.file("job.json");
  const std::string shorter(3000, 'a'), longer(9000, 'b');
  write_file_atomically(path, shorter);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int i = 0; !stop; ++i) write_file_atomically(path, i % 2 ? shorter : longer);
  });
  int torn = 0, reads = 0;
  for (; reads < 3000; ++reads) {
    try {
      const std::string got = read_file(path, 1 << 20);
      torn += got != shorter && got != longer;
    } catch (const EngineError&) {
      ++torn;  // a short read
    }
  }
  stop = true;
  writer.join();
  EXPECT_EQ(torn, 0) << "of " << reads << " reads";
}

TEST(FileIo, ALimitAndAMissingFileAreClearErrors) {
  const test::ScopedDir dir("file_io_limits");
  write_file_atomically(dir.file("big"), std::string(100, 'x'));
  try {
    read_file(dir.file("big"), 99);
    ADD_FAILURE() << "read past the limit";
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), ErrorCode::TooLarge);
  }
  EXPECT_EQ(read_file(dir.file("big"), 100).size(), 100u);
  try {
    read_file(dir.file("absent"), 100);
    ADD_FAILURE() << "read a missing file";
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), ErrorCode::NotFound);
  }
}

}  // namespace
}  // namespace drift
