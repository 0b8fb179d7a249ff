#pragma once
// WorkerPool: the threads engine work runs on, apart from the network threads, so a long
// plan or import never stalls another connection. Jobs (plans, simulations run whole,
// imports) are admitted up to a limit; small tasks (one simulation step) always are, and
// run on threads of their own.
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>

namespace drift::app {

class WorkerPool {
 public:
  WorkerPool(std::size_t threads, std::size_t max_jobs);
  ~WorkerPool();  // waits for what is running
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Throws ApiError(503, "busy") when max_jobs are waiting for a thread.
  void submit_job(std::function<void()> job);
  void submit_task(std::function<void()> task);
  std::size_t jobs_waiting() const { return jobs_.load(); }
  std::size_t max_jobs() const { return max_jobs_; }
  void join();  // finishes everything queued and stops the threads

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t max_jobs_;
  std::atomic<std::size_t> jobs_{0};
};

}  // namespace drift::app
