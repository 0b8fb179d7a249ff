#include "server/app/serve_config.hpp"

#include "engine/core/engine_error.hpp"

namespace drift::app {

bool is_loopback_host(const std::string& host) {
  return host == "localhost" || host == "::1" || host == "[::1]" || host.rfind("127.", 0) == 0;
}

void ServeConfig::validate() const {
  auto bad = [](const std::string& m) { throw EngineError(ErrorCode::InvalidArgument, m); };
  if (host.empty()) bad("--host must not be empty");
  if (!is_loopback_host(host) && token.empty()) {
    bad("refusing to listen on " + host +
        " without an API token: anyone on that network could drive the server. Pass --token T "
        "(or set DRIFT_TOKEN), or bind to 127.0.0.1");
  }
  if (!token.empty() && token.size() < 8) bad("--token must be at least 8 characters");
  if (io_threads < 1 || io_threads > 64) bad("--threads must be 1-64");
  if (workers < 1 || workers > 64) bad("workers must be 1-64");
  if (max_jobs < 1) bad("max jobs must be at least 1");
  if (max_upload_bytes < 1024) bad("--max-upload-mb must be at least 1");
  if (max_ws_message_bytes < 1024) bad("the WebSocket message limit must be at least 1 KiB");
}

}  // namespace drift::app
