#include "server/app/server_metrics.hpp"

#include <sstream>
#include <tuple>

namespace drift::app {

void ServerMetrics::record_request(const std::string& route, const std::string& method, int status, double seconds) {
  std::lock_guard lock(mutex_);
  requests_[{route, method, status}]++;
  Histogram& h = latency_[route];
  for (std::size_t i = 0; i < kBuckets.size(); ++i) {
    if (seconds <= kBuckets[i]) h.counts[i]++;
  }
  h.count++;
  h.sum += seconds;
}

std::string ServerMetrics::render(const Gauges& g) const {
  std::ostringstream out;
  out << "# HELP drift_http_requests_total HTTP requests by route pattern, method and status.\n"
      << "# TYPE drift_http_requests_total counter\n";
  std::lock_guard lock(mutex_);
  for (const auto& [key, n] : requests_) {
    const auto& [route, method, status] = key;
    out << "drift_http_requests_total{route=\"" << route << "\",method=\"" << method << "\",status=\"" << status
        << "\"} " << n << "\n";
  }
  out << "# HELP drift_http_request_duration_seconds HTTP request latency by route pattern.\n"
      << "# TYPE drift_http_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_) {
    for (std::size_t i = 0; i < kBuckets.size(); ++i) {
      out << "drift_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\"" << kBuckets[i] << "\"} "
          << h.counts[i] << "\n";
    }
    out << "drift_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\"+Inf\"} " << h.count << "\n"
        << "drift_http_request_duration_seconds_sum{route=\"" << route << "\"} " << h.sum << "\n"
        << "drift_http_request_duration_seconds_count{route=\"" << route << "\"} " << h.count << "\n";
  }
  auto gauge = [&](const char* name, const char* help, double v) {
    out << "# HELP " << name << " " << help << "\n# TYPE " << name << " gauge\n" << name << " " << v << "\n";
  };
  auto counter = [&](const char* name, const char* help, std::uint64_t v) {
    out << "# HELP " << name << " " << help << "\n# TYPE " << name << " counter\n" << name << " " << v << "\n";
  };
  gauge("drift_jobs_waiting", "Engine jobs waiting for a worker thread.", static_cast<double>(g.jobs_waiting));
  gauge("drift_jobs_limit", "Engine jobs that may wait at once.", static_cast<double>(g.jobs_limit));
  gauge("drift_import_jobs_running", "Cloud imports queued or running.", static_cast<double>(g.import_jobs));
  gauge("drift_ws_sessions", "Open WebSocket sessions.", static_cast<double>(g.sessions));
  gauge("drift_maps", "Maps in the store.", static_cast<double>(g.maps));
  counter("drift_ws_sessions_total", "WebSocket sessions opened.", sessions_total_.load());
  counter("drift_ws_frames_sent_total", "Simulation frames written to sockets.", frames_sent_.load());
  counter("drift_ws_frames_coalesced_total", "Simulation frames replaced by a newer one before a slow client read them.",
          frames_coalesced_.load());
  counter("drift_ws_search_batches_sent_total", "Search batches written to sockets.", batches_sent_.load());
  counter("drift_ws_search_batches_merged_total", "Search batches merged into a waiting one for a slow client.",
          batches_merged_.load());
  counter("drift_foxglove_messages_sent_total", "Message data frames written to Foxglove clients.", foxglove_sent_.load());
  counter("drift_foxglove_messages_dropped_total", "Message data frames dropped for Foxglove clients reading too slowly.",
          foxglove_dropped_.load());
  return out.str();
}

}  // namespace drift::app
