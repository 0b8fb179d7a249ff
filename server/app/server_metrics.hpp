#pragma once
// ServerMetrics: the counters behind GET /metrics, rendered in the Prometheus text format.
// Requests by route (the pattern, not the raw path, so ids do not explode the series) and
// status, latency histograms by route, WebSocket messages sent and coalesced. Thread-safe.
#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace drift::app {

class ServerMetrics {
 public:
  void record_request(const std::string& route, const std::string& method, int status, double seconds);
  void frame_sent() { frames_sent_++; }
  void frame_coalesced() { frames_coalesced_++; }
  void search_batch_sent() { batches_sent_++; }
  void search_batch_merged() { batches_merged_++; }
  void session_opened() { sessions_total_++; }
  void foxglove_messages_sent(std::uint64_t n) { foxglove_sent_ += n; }
  void foxglove_messages_dropped(std::uint64_t n) { foxglove_dropped_ += n; }

  struct Gauges {
    std::size_t jobs_waiting = 0, jobs_limit = 0, import_jobs = 0, sessions = 0, maps = 0;
  };
  std::string render(const Gauges& g) const;

 private:
  static constexpr std::array<double, 14> kBuckets = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                      0.1,    0.25,  0.5,    1.0,   2.5,  5.0,  10.0};
  struct Histogram {
    std::array<std::uint64_t, kBuckets.size()> counts{};
    std::uint64_t count = 0;
    double sum = 0.0;
  };
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, std::uint64_t> requests_;
  std::map<std::string, Histogram> latency_;
  std::atomic<std::uint64_t> frames_sent_{0}, frames_coalesced_{0}, batches_sent_{0}, batches_merged_{0},
      sessions_total_{0}, foxglove_sent_{0}, foxglove_dropped_{0};
};

}  // namespace drift::app
