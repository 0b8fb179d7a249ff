#pragma once
// A real `drift serve` in the test process, on a free loopback port, with its own data dir
// and a small web dir; the bundled maps are its maps.
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

#include "server/app/serve_config.hpp"
#include "server/http/http_server.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift::test {

class TestServer {
 public:
  explicit TestServer(const std::function<void(app::ServeConfig&)>& configure = {},
                      std::filesystem::path data_dir = {})
      : dir_("server") {
    const std::filesystem::path& root_ = dir_.path();
    config_.port = 0;
    config_.maps_dir = DRIFT_MAPS_DIR;
    config_.data_dir = data_dir.empty() ? (root_ / "data").string() : data_dir.string();
    config_.web_dir = (root_ / "web").string();
    config_.log_requests = false;
    std::filesystem::create_directories(root_ / "web" / "js");
    std::ofstream(root_ / "web" / "index.html") << "<!doctype html><title>Drift</title>";
    std::ofstream(root_ / "web" / "js" / "app.js") << "export const ok = 1;\n";
    std::ofstream(root_ / "secret.txt") << "outside web/";
    if (configure) configure(config_);
    server_ = std::make_unique<http::HttpServer>(config_);
    server_->start();
  }
  std::uint16_t port() const { return server_->port(); }
  const app::ServeConfig& config() const { return config_; }
  void stop() { server_->shutdown(); }

 private:
  ScopedDir dir_;  // the web dir and the default data dir; goes after the server
  app::ServeConfig config_;
  std::unique_ptr<http::HttpServer> server_;
};

}  // namespace drift::test
