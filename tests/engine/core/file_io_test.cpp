// read_file against a file another writer keeps replacing (write_file_atomically: a write
// under a temporary name, renamed into place), as replicas sharing a data folder do with
// job files: every read is one whole version, never a torn mix of one's size and another's
// bytes.
#include "engine/core/file_io.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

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

// Claims, as replicas make them: several writers race to create each name. Exactly one wins
// each, and whoever loses reads the winner's whole bytes at once, never an empty file (what
// an O_EXCL create and then a write shows between the two, and leaves behind on a crash).
TEST(FileIo, ExactlyOneOfRacingCreatorsWinsAndTheFileIsNeverSeenEmpty) {
  const test::ScopedDir dir("file_io_claims");
  constexpr int kRounds = 2000, kWriters = 4;
  std::vector<std::atomic<int>> winners(kRounds);
  std::atomic<int> not_whole{0};
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&, w] {
      const std::string mine = "writer-" + std::to_string(w);
      for (int r = 0; r < kRounds; ++r) {
        const std::string path = dir.file("claim" + std::to_string(r) + ".lock");
        if (create_file_exclusively(path, mine)) {
          ++winners[r];
        } else if (read_file(path, 64).rfind("writer-", 0) != 0) {
          ++not_whole;
        }
      }
    });
  }
  for (auto& t : writers) t.join();
  for (int r = 0; r < kRounds; ++r) EXPECT_EQ(winners[r], 1) << "claim " << r;
  EXPECT_EQ(not_whole, 0);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    ++files;
  }
  EXPECT_EQ(files, kRounds);
  try {
    create_file_exclusively(dir.file("no_such_dir/claim.lock"), "x");
    ADD_FAILURE() << "created a file in a missing folder";
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError);
  }
}

}  // namespace
}  // namespace drift
