#include "server/app/serve_config.hpp"

#include <algorithm>

#include "engine/core/engine_error.hpp"

namespace drift::app {

bool origin_allowed(const ServeConfig& config, std::string_view origin, std::string_view host) {
  if (origin.empty()) return true;
  for (const char* scheme : {"http://", "https://"}) {
    if (origin.starts_with(scheme) && origin.substr(std::string_view(scheme).size()) == host) return true;
  }
  return std::find(config.allowed_origins.begin(), config.allowed_origins.end(), origin) != config.allowed_origins.end();
}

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
  if (!(drain_delay_s >= 0 && drain_delay_s <= 600)) bad("--drain-seconds must be 0-600");
  if (max_ws_message_bytes < 1024) bad("the WebSocket message limit must be at least 1 KiB");
  if (allowed_origins.size() > 16) bad("--allow-origin: at most 16 origins");
  for (const std::string& o : allowed_origins) {
    const std::size_t scheme = o.starts_with("https://") ? 8 : o.starts_with("http://") ? 7 : 0;
    const bool plain = o.size() <= 200 && std::all_of(o.begin(), o.end(), [](char c) { return c > ' ' && c < 127; });
    if (scheme == 0 || o.size() == scheme || o.find('/', scheme) != std::string::npos || !plain) {
      bad("--allow-origin: '" + o.substr(0, 200) + "' is not an origin like https://app.foxglove.dev (scheme://host[:port], no path)");
    }
  }
}

}  // namespace drift::app
