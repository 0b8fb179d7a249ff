#pragma once
// HttpServer: `drift serve`. Accepts connections on an io_context run by a few threads;
// each connection is an HttpSession (http_session.cpp) that may become a WebSocket
// session (server/ws). Engine work runs on a separate worker pool. shutdown() is graceful:
// no new connections, requests in flight finish, simulations stop, imports are
// cancelled (nothing half-written becomes a map), then the threads end.
#include <cstdint>
#include <memory>

#include "server/app/serve_config.hpp"

namespace drift::http {

class HttpServer {
 public:
  // Throws EngineError for a bad configuration or when the data dir cannot be made.
  explicit HttpServer(app::ServeConfig config);
  ~HttpServer();  // shuts down if still running
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds and starts the threads; throws EngineError(IoError) when the address is taken.
  void start();
  std::uint16_t port() const;
  // Blocks until SIGINT or SIGTERM arrives (then shuts down), or until shutdown().
  void run_until_signal();
  void shutdown();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace drift::http
