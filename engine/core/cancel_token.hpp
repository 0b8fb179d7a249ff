#pragma once
// A flag a caller sets to stop long engine work; the engine polls it every N steps.
#include <atomic>

namespace drift {

class CancelToken {
 public:
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancelled_{false};
};

}  // namespace drift
