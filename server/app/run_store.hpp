#pragma once
// RunStore: recorded runs (MCAP files) under <data-dir>/runs, named by a random id, written
// atomically, the newest `keep` kept. Thread-safe.
#include <filesystem>
#include <mutex>
#include <string>

namespace drift::app {

class RunStore {
 public:
  explicit RunStore(std::filesystem::path dir, std::size_t keep = 32);
  static std::string new_id();  // 16 random hex digits
  // Throws EngineError(IoError) when it cannot be written.
  void save(const std::string& id, const std::string& bytes, const std::string& extension);
  // The file of a run; throws ApiError 404 for an id that is not one, or is gone.
  std::filesystem::path path(const std::string& id, const std::string& extension) const;

 private:
  void drop_oldest();  // caller holds mutex_

  std::filesystem::path dir_;
  std::size_t keep_;
  std::mutex mutex_;
};

}  // namespace drift::app
