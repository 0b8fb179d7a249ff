#include "server/http/http_server.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <future>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "engine/core/engine_error.hpp"
#include "server/app/utc_time.hpp"
#include "server/codec/json_text.hpp"
#include "server/http/http_session.hpp"

namespace drift::http {

namespace net = boost::asio;
using tcp = net::ip::tcp;

void log_line(const ServerContext& ctx, const std::string& method, const std::string& path, int status,
              std::size_t bytes, double ms, const char* extra) {
  if (!ctx.config.log_requests) return;
  nlohmann::json j = {{"ts", app::iso_utc(std::time(nullptr))}, {"method", method}, {"path", path}, {"status", status},
                      {"bytes", bytes}, {"ms", std::round(ms * 1000.0) / 1000.0}};
  if (extra) j["note"] = extra;
  const std::string line = codec::json_text(j) + "\n";
  std::cerr << line << std::flush;
}

struct HttpServer::Impl {
  explicit Impl(app::ServeConfig c)
      : config(std::move(c)),
        store(config.maps_dir, config.data_dir, 6, config.max_cells, config.tile_maps_over_cells),
        pool(config.workers, config.max_jobs),
        jobs(store, pool),
        api(config, store, jobs, pool, metrics, [this] { return ws_sessions.load(); }, [this] { return stopping.load(); }),
        ctx{config, store, pool, jobs, metrics, api, connections, ws_sessions, stopping, foxglove},
        ioc(static_cast<int>(config.io_threads)),
        acceptor(net::make_strand(ioc)),
        signals(ioc) {}

  void accept() {
    acceptor.async_accept(net::make_strand(ioc), [this](boost::system::error_code ec, tcp::socket socket) {
      if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
      if (!ec) {
        boost::system::error_code nodelay_ec;
        socket.set_option(tcp::no_delay(true), nodelay_ec);
        start_http_session(std::move(socket), ctx);
      }
      accept();
    });
  }

  app::ServeConfig config;
  app::MapStore store;
  app::WorkerPool pool;
  app::JobRegistry jobs;
  app::ServerMetrics metrics;
  std::atomic<std::size_t> ws_sessions{0};
  std::atomic<bool> stopping{false};
  ConnectionList connections;
  foxglove::FoxgloveHub foxglove;
  RestApi api;
  ServerContext ctx;
  net::io_context ioc;
  std::optional<net::executor_work_guard<net::io_context::executor_type>> work;
  tcp::acceptor acceptor;
  net::signal_set signals;
  std::vector<std::thread> threads;
  std::mutex mutex;
  std::condition_variable stopped_cv;
  bool started = false, stopped = false, signalled = false;
  std::uint16_t port = 0;
};

HttpServer::HttpServer(app::ServeConfig config) {
  config.validate();
  impl_ = std::make_unique<Impl>(std::move(config));
}

HttpServer::~HttpServer() { shutdown(); }

void HttpServer::start() {
  Impl& s = *impl_;
  boost::system::error_code ec;
  const auto address = net::ip::make_address(s.config.host == "localhost" ? "127.0.0.1" : s.config.host, ec);
  if (ec) throw EngineError(ErrorCode::InvalidArgument, "--host '" + s.config.host + "' is not an IP address");
  const tcp::endpoint endpoint(address, s.config.port);
  s.acceptor.open(endpoint.protocol(), ec);
  if (!ec) s.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(endpoint, ec);
  if (!ec) s.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    throw EngineError(ErrorCode::IoError, "cannot listen on " + s.config.host + ":" + std::to_string(s.config.port) +
                                              ": " + ec.message());
  }
  s.port = s.acceptor.local_endpoint().port();
  s.accept();
  // A request whose answer a worker is still computing has no operation pending on the loop;
  // without this guard the loop could run out of work during a shutdown and return before
  // that answer is written (found by the ThreadSanitizer run, whose slowness made the plan
  // outlast the last WebSocket close: the client waited for ever).
  s.work.emplace(s.ioc.get_executor());
  for (std::size_t i = 0; i < s.config.io_threads; ++i) s.threads.emplace_back([&s] { s.ioc.run(); });
  s.started = true;
}

std::uint16_t HttpServer::port() const { return impl_->port; }

void HttpServer::run_until_signal() {
  Impl& s = *impl_;
  // Only `drift serve` listens for signals; a server inside a test leaves them alone.
  s.signals.add(SIGINT);
  s.signals.add(SIGTERM);
  s.signals.async_wait([&s](boost::system::error_code e, int) {
    if (e) return;
    std::lock_guard lock(s.mutex);
    s.signalled = true;
    s.stopped_cv.notify_all();
  });
  {
    std::unique_lock lock(s.mutex);
    s.stopped_cv.wait(lock, [&] { return s.signalled || s.stopped; });
  }
  shutdown();
}

void HttpServer::shutdown() {
  Impl& s = *impl_;
  {
    std::unique_lock lock(s.mutex);
    if (!s.started || s.stopped) return;
    if (s.stopping.exchange(true)) {
      // Another thread is shutting down: wait for it to finish.
      s.stopped_cv.wait(lock, [&] { return s.stopped; });
      return;
    }
  }
  // Draining: health answers 503 (stopping is set) while everything else is still served, so
  // a load balancer polling health moves away before the listener closes.
  if (s.config.drain_delay_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(s.config.drain_delay_s));
  // No new connections; every live one finishes what it does and closes. The close runs on
  // the acceptor's strand, after any accept already completing there has registered its
  // connection: wait for it, or a connection accepted just then would miss the list below.
  std::promise<void> closed;
  net::post(s.acceptor.get_executor(), [&s, &closed] {
    boost::system::error_code ec;
    s.acceptor.close(ec);
    s.signals.cancel(ec);
    closed.set_value();
  });
  closed.get_future().wait();
  s.jobs.cancel_all();
  for (const auto& c : s.connections.live()) c->shutdown();
  // Requests in flight get a grace period, then the loop is stopped.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!s.connections.live().empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  s.pool.join();
  s.work.reset();
  s.ioc.stop();
  for (auto& t : s.threads) {
    if (t.joinable() && t.get_id() != std::this_thread::get_id()) t.join();
  }
  std::lock_guard lock(s.mutex);
  s.stopped = true;
  s.stopped_cv.notify_all();
}

}  // namespace drift::http
