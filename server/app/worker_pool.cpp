#include "server/app/worker_pool.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>
#include <iostream>

#include "server/app/api_error.hpp"

namespace drift::app {

namespace {

// A task reports its own errors; one that escapes is logged, never allowed to end a thread.
void run_guarded(const std::function<void()>& task) {
  try {
    task();
  } catch (const std::exception& e) {
    std::cerr << "drift serve: a worker task failed: " << e.what() << "\n";
  }
}

}  // namespace

// Two sets of threads: jobs (plans, simulation set-ups, imports: milliseconds to seconds)
// and tasks (one simulation step: well under a millisecond), so a burst of plans never
// holds up the frames of the simulations already running.
struct WorkerPool::Impl {
  explicit Impl(std::size_t threads) : jobs(threads), tasks(threads) {}
  boost::asio::thread_pool jobs, tasks;
};

WorkerPool::WorkerPool(std::size_t threads, std::size_t max_jobs)
    : impl_(std::make_unique<Impl>(threads == 0 ? 1 : threads)), max_jobs_(max_jobs) {}

WorkerPool::~WorkerPool() { join(); }

void WorkerPool::submit_job(std::function<void()> job) {
  if (jobs_.fetch_add(1) >= max_jobs_) {
    jobs_.fetch_sub(1);
    throw ApiError(503, "busy", "the server is running " + std::to_string(max_jobs_) + " jobs; try again shortly");
  }
  // The limit is on jobs waiting: one leaves the count as it starts (the threads bound
  // the running ones), so a reply sent from inside a job never races its own slot.
  boost::asio::post(impl_->jobs, [this, job = std::move(job)] {
    jobs_.fetch_sub(1);
    run_guarded(job);
  });
}

void WorkerPool::submit_task(std::function<void()> task) {
  boost::asio::post(impl_->tasks, [task = std::move(task)] { run_guarded(task); });
}

void WorkerPool::join() {
  impl_->jobs.join();
  impl_->tasks.join();
}

}  // namespace drift::app
