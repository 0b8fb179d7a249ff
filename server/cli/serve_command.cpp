// `drift serve`: the HTTP + WebSocket server on the bundled maps, until SIGINT or SIGTERM.
#include <cstdlib>
#include <iostream>

#include "server/app/serve_config.hpp"
#include "server/cli/cli_args.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/run_command.hpp"
#include "server/http/http_server.hpp"

namespace drift::cli {

namespace {

constexpr const char* kServeUsage =
    "usage: drift serve [--host 127.0.0.1] [--port 8080] [--data-dir drift-data] [--maps-dir maps]\n"
    "                   [--web-dir web] [--threads N] [--workers N] [--max-jobs N] [--max-upload-mb N]\n"
    "                   [--max-cells N] [--token T] [--allow-origin URL,...] [--drain-seconds S] [--quiet]\n"
    "  --max-cells: the largest map served, uploaded or imported (default 67108864; a 2 km x 1 km\n"
    "  level at 0.1 m is 200000000).\n"
    "  The token may also come from DRIFT_TOKEN. Binding beyond loopback needs one.\n"
    "  On SIGTERM, health answers 503 for --drain-seconds (default 0) while requests are still\n"
    "  served; then the listener closes and requests in flight finish.\n";

}  // namespace

int run_serve(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_command("serve", kServeUsage, err, [&]() -> int {
    const CliArgs a(args,
                    {"host", "port", "data-dir", "maps-dir", "web-dir", "threads", "workers", "max-jobs",
                     "max-upload-mb", "max-cells", "token", "allow-origin", "drain-seconds"},
                    {"help", "quiet"});
    if (a.has("help")) {
      out << kServeUsage;
      return 0;
    }
    if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional().front() + "'");
    app::ServeConfig c;
    c.host = a.get_or("host", c.host);
    c.port = static_cast<std::uint16_t>(a.integer_in("port", c.port, 0, 65535));
    c.data_dir = a.get_or("data-dir", c.data_dir);
    c.maps_dir = a.get_or("maps-dir", c.maps_dir);
    c.web_dir = a.get_or("web-dir", c.web_dir);
    c.io_threads = static_cast<std::size_t>(a.integer_in("threads", static_cast<long long>(c.io_threads), 1, 64));
    c.workers = static_cast<std::size_t>(a.integer_in("workers", static_cast<long long>(c.workers), 1, 64));
    c.max_jobs = static_cast<std::size_t>(a.integer_in("max-jobs", static_cast<long long>(c.max_jobs), 1, 10000));
    c.max_upload_bytes = static_cast<std::uint64_t>(a.integer_in("max-upload-mb", static_cast<long long>(c.max_upload_bytes >> 20), 1, 1 << 20)) << 20;
    c.max_cells = a.integer_in("max-cells", c.max_cells, 1, 1LL << 31);
    if (const char* env = std::getenv("DRIFT_TOKEN")) c.token = env;
    c.token = a.get_or("token", c.token);
    // Pages elsewhere that may open the sockets, e.g. https://app.foxglove.dev.
    if (const auto origins = a.get("allow-origin")) {
      std::size_t from = 0;
      while (from <= origins->size()) {
        const std::size_t comma = std::min(origins->find(',', from), origins->size());
        c.allowed_origins.push_back(origins->substr(from, comma - from));
        from = comma + 1;
      }
    }
    c.drain_delay_s = a.number("drain-seconds", c.drain_delay_s);
    c.log_requests = !a.has("quiet");
    http::HttpServer server(c);
    server.start();
    err << "drift serve: listening on http://" << c.host << ":" << server.port() << "/ (maps from " << c.maps_dir
        << ", data in " << c.data_dir << (c.token.empty() ? "" : ", token required") << ")" << std::endl;
    server.run_until_signal();
    err << "drift serve: stopped" << std::endl;
    return 0;
  });
}

}  // namespace drift::cli
