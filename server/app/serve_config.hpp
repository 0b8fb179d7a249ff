#pragma once
// What `drift serve` runs with: network, folders, and the limits on what a client may ask.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <string>
#include <vector>

#include "engine/grid/occupancy_grid.hpp"
#include "engine/grid/tile_directory.hpp"
#include "server/codec/bounded_json.hpp"
#include "server/codec/request_json.hpp"

namespace drift::app {

struct ServeConfig {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8080;          // 0 picks a free port
  std::string data_dir = "drift-data";
  std::string maps_dir = "maps";
  std::string web_dir = "web";
  std::size_t io_threads = 2;
  std::size_t workers = 2;            // engine threads
  std::size_t max_jobs = 64;          // plans, simulation set-ups and imports waiting for a worker
  std::size_t max_sessions = 128;     // WebSocket sessions at once
  std::uint64_t max_upload_bytes = 512ull << 20;
  std::int64_t max_cells = kDefaultMaxCells;  // the largest map served, uploaded or imported
  // A map of more cells, uploaded or imported, is stored as a tile directory (an upload read
  // a row at a time: its dense grid is never held; docs/map_formats.md).
  std::int64_t tile_maps_over_cells = kDefaultTileMapsOverCells;
  codec::JsonLimits json;             // request bodies and WebSocket messages
  std::size_t max_ws_message_bytes = 1 << 20;
  std::size_t ws_queue_bytes = 8 << 20;   // a session's unsent messages; past it the session ends
  double header_timeout_s = 10.0;     // to read a request's headers (slow clients are cut off)
  double body_timeout_s = 60.0;       // between two chunks of a body
  double idle_timeout_s = 30.0;       // keep-alive connection with no request
  // After SIGTERM: how long health answers 503 while the server still accepts and serves,
  // so a load balancer that polls health moves away before the listener closes.
  double drain_delay_s = 0.0;
  codec::EngineBudget budget;
  std::string token;                  // empty: no token; required beyond loopback
  // Pages of other origins whose WebSocket upgrades are accepted besides this server's own
  // ("https://app.foxglove.dev"): exact scheme://host[:port] strings.
  std::vector<std::string> allowed_origins;
  bool log_requests = true;

  // Throws EngineError(InvalidArgument) for values out of range, and for a non-loopback
  // host without a token.
  void validate() const;
};

// Whether a WebSocket upgrade's Origin may drive this server: none (not a browser), the
// server's own page (http(s)://<Host>), or one of allowed_origins.
bool origin_allowed(const ServeConfig& config, std::string_view origin, std::string_view host);

// 127.0.0.0/8, ::1 and "localhost".
bool is_loopback_host(const std::string& host);

}  // namespace drift::app
