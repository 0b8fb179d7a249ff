#pragma once
// The tests' one temporary directory: fresh under the system's temporary folder, named after
// the test and unique in the process, and removed with all it holds when the object goes
// (also when the test fails).
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <system_error>

namespace drift::test {

class ScopedDir {
 public:
  explicit ScopedDir(const std::string& name) {
    static std::atomic<int> n{0};
    path_ = std::filesystem::temp_directory_path() /
            ("drift_" + name + "_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScopedDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScopedDir(const ScopedDir&) = delete;
  ScopedDir& operator=(const ScopedDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace drift::test
