// drift_load: measures a running `drift serve` from outside, over loopback.
//
//   drift_load rest --port P [--requests N] [--map demo]
//       sequential POST /api/v1/plan: client latency, the engine time the server reports
//       (Server-Timing), and their difference, the server's own overhead (p50, p99).
//   drift_load ws --port P [--sessions 50] [--seconds 60] [--speed 2] [--map demo] [--pid SERVER_PID]
//       that many WebSocket simulations at once, each restarted when it ends. A frame's
//       lateness is its arrival minus its schedule (simulated time / speed), measured from
//       the run's earliest frame; it is on time within one frame period. Reports frames,
//       on-time share, lateness percentiles and the server's resident memory every 5 s.
#include <utility>  // boost 1.74 asio/awaitable.hpp needs std::exchange declared first
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/load_stats.hpp"
#include "tests/support/test_client.hpp"

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace websocket = boost::beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

std::map<std::string, std::string> parse_args(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 2; i + 1 < argc; i += 2) a[std::string(argv[i]).substr(2)] = argv[i + 1];
  return a;
}

using drift::bench::percentile;
using drift::bench::rss_of;

int run_rest(const std::map<std::string, std::string>& a) {
  const int port = std::stoi(a.at("port"));
  const int n = a.count("requests") ? std::stoi(a.at("requests")) : 500;
  const std::string map = a.count("map") ? a.at("map") : "demo";
  drift::test::HttpConnection http(static_cast<std::uint16_t>(port));
  const std::string body = json{{"map", map}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}}.dump();
  std::vector<double> total, engine, overhead, encode;
  std::size_t bytes = 0;
  for (int i = 0; i < n; ++i) {
    const auto t0 = Clock::now();
    const drift::test::HttpReply res = http.request("POST", "/api/v1/plan", body);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const std::string timing = res.header("Server-Timing");
    double eng = 0, enc = 0;
    if (!timing.empty()) {
      eng = std::stod(timing.substr(timing.find("engine;dur=") + 11));
      enc = std::stod(timing.substr(timing.find("encode;dur=") + 11));
    }
    if (res.status != 200) {
      std::cerr << "plan failed: " << res.status << " " << res.body << "\n";
      return 1;
    }
    bytes = res.body.size();
    if (i < 20) continue;  // warm-up: the first plans build the planning map and its planner
    total.push_back(ms);
    engine.push_back(eng);
    overhead.push_back(ms - eng);
    encode.push_back(enc);
  }
  std::cout << json{{"requests", total.size()},
                    {"latency_ms", {{"p50", percentile(total, 0.5)}, {"p99", percentile(total, 0.99)}}},
                    {"engine_ms", {{"p50", percentile(engine, 0.5)}, {"p99", percentile(engine, 0.99)}}},
                    {"overhead_ms", {{"p50", percentile(overhead, 0.5)}, {"p99", percentile(overhead, 0.99)}}},
                    {"of_which_json_encoding_ms", {{"p50", percentile(encode, 0.5)}, {"p99", percentile(encode, 0.99)}}},
                    {"response_bytes", bytes}}
                   .dump(2)
            << "\n";
  return 0;
}

struct WsStats {
  std::uint64_t frames = 0, on_time = 0, gaps = 0, runs = 0, errors = 0;
  std::vector<double> lateness_ms;
};

class SimSession : public std::enable_shared_from_this<SimSession> {
 public:
  SimSession(net::io_context& ioc, int port, std::string request, double speed, WsStats& stats, Clock::time_point end)
      : ws_(net::make_strand(ioc)), port_(port), request_(std::move(request)), speed_(speed), stats_(stats), end_(end) {}

  void start() {
    auto self = shared_from_this();
    beast::get_lowest_layer(ws_).async_connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port_)),
                                               [self](beast::error_code ec) {
                                                 if (ec) return self->fail("connect", ec);
                                                 self->ws_.async_handshake("127.0.0.1", "/api/v1/ws", [self](beast::error_code e) {
                                                   if (e) return self->fail("handshake", e);
                                                   self->send_simulate();
                                                   self->read();
                                                 });
                                               });
  }

 private:
  void fail(const char* what, beast::error_code ec) {
    if (Clock::now() < end_) {
      std::cerr << what << ": " << ec.message() << "\n";
      stats_.errors++;
    }
  }
  // A run's frames: lateness against its own best frame; on time within one frame period.
  void flush() {
    if (offsets_.empty()) return;
    const double best = *std::min_element(offsets_.begin(), offsets_.end());
    for (double o : offsets_) {
      stats_.lateness_ms.push_back(o - best);
      if (o - best <= 100.0 / speed_) stats_.on_time++;
    }
    offsets_.clear();
  }
  void send_simulate() {
    last_step_ = -1;
    auto self = shared_from_this();
    out_ = request_;
    ws_.async_write(net::buffer(out_), [self](beast::error_code ec, std::size_t) {
      if (ec) self->fail("write", ec);
    });
  }
  void read() {
    auto self = shared_from_this();
    ws_.async_read(buffer_, [self](beast::error_code ec, std::size_t) {
      if (ec) return self->fail("read", ec);
      const auto now = Clock::now();
      const json m = json::parse(beast::buffers_to_string(self->buffer_.data()), nullptr, false);
      self->buffer_.consume(self->buffer_.size());
      const std::string type = m.is_object() ? m.value("type", "") : "";
      if (type == "frame" && now < self->end_) {
        const double t = m["t"].get<double>();
        const int step = m["step"].get<int>();
        if (self->last_step_ >= 0 && step != self->last_step_ + 1) self->stats_.gaps += step - self->last_step_ - 1;
        self->last_step_ = step;
        // Arrival minus schedule, up to a constant: the run's best frame sets the constant.
        self->offsets_.push_back(std::chrono::duration<double, std::milli>(now - self->origin_).count() -
                                 1000.0 * t / self->speed_);
        self->stats_.frames++;
      } else if (type == "done") {
        self->stats_.runs++;
        self->flush();
        if (now < self->end_) self->send_simulate();
      } else if (type == "error") {
        std::cerr << m.dump() << "\n";
        self->stats_.errors++;
      }
      if (now >= self->end_) {
        self->flush();
        self->ws_.async_close(websocket::close_code::normal, [self](beast::error_code) {});
        return;
      }
      self->read();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  int port_;
  std::string request_, out_;
  double speed_;
  WsStats& stats_;
  Clock::time_point end_;
  beast::flat_buffer buffer_;
  Clock::time_point origin_ = Clock::now();
  std::vector<double> offsets_;
  int last_step_ = -1;
};

int run_ws(const std::map<std::string, std::string>& a) {
  const int port = std::stoi(a.at("port"));
  const int sessions = a.count("sessions") ? std::stoi(a.at("sessions")) : 50;
  const double seconds = a.count("seconds") ? std::stod(a.at("seconds")) : 60.0;
  const double speed = a.count("speed") ? std::stod(a.at("speed")) : 2.0;
  const std::string map = a.count("map") ? a.at("map") : "demo";
  const int pid = a.count("pid") ? std::stoi(a.at("pid")) : 0;
  const std::string request =
      json{{"type", "simulate"}, {"map", map}, {"start", {4, 11.5, 0}}, {"goal", {76, 31.5}}, {"speed", speed}}.dump();
  net::io_context ioc;
  WsStats stats;
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  for (int i = 0; i < sessions; ++i) std::make_shared<SimSession>(ioc, port, request, speed, stats, end)->start();
  json memory = json::array();
  net::steady_timer sampler(ioc);
  std::function<void()> sample = [&] {
    if (pid) {
      memory.push_back({{"t_s", std::round(std::chrono::duration<double>(Clock::now() - start).count())},
                        {"rss_mb", static_cast<double>(rss_of(pid)) / 1048576.0}});
    }
    if (Clock::now() < end) {
      sampler.expires_after(std::chrono::seconds(5));
      sampler.async_wait([&](beast::error_code ec) {
        if (!ec) sample();
      });
    }
  };
  sample();
  ioc.run_for(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds + 5)));
  const double expected = sessions * seconds * speed * 10.0;
  std::cout << json{{"sessions", sessions},
                    {"seconds", seconds},
                    {"frames_per_second_each", speed * 10.0},
                    {"frames", stats.frames},
                    {"frames_expected_approx", expected},
                    {"on_time_share", stats.frames ? static_cast<double>(stats.on_time) / static_cast<double>(stats.frames) : 0.0},
                    {"missing_frames", stats.gaps},
                    {"lateness_ms", {{"p50", percentile(stats.lateness_ms, 0.5)}, {"p99", percentile(stats.lateness_ms, 0.99)}}},
                    {"runs_completed", stats.runs},
                    {"errors", stats.errors},
                    {"server_rss", memory}}
                   .dump(2)
            << "\n";
  return stats.errors == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: drift_load rest|ws --port P [options]\n";
    return 2;
  }
  const std::string mode = argv[1];
  const auto a = parse_args(argc, argv);
  if (!a.count("port")) {
    std::cerr << "--port is required\n";
    return 2;
  }
  if (mode == "rest") return run_rest(a);
  if (mode == "ws") return run_ws(a);
  std::cerr << "usage: drift_load rest|ws --port P [options]\n";
  return 2;
}
