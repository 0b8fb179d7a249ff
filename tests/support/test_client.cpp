#include "tests/support/test_client.hpp"

#include <sys/socket.h>
#include <sys/time.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <fstream>
#include <optional>
#include <stdexcept>

namespace drift::test {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace websocket = boost::beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

void set_timeout(tcp::socket& s, std::chrono::milliseconds t) {
  timeval tv{};
  tv.tv_sec = static_cast<long>(t.count() / 1000);
  tv.tv_usec = static_cast<long>((t.count() % 1000) * 1000);
  if (tv.tv_sec == 0 && tv.tv_usec == 0) tv.tv_usec = 1000;
  ::setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(s.native_handle(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

}  // namespace

std::string HttpReply::header(const std::string& name) const {
  for (const auto& [k, v] : headers) {
    if (beast::iequals(k, name)) return v;
  }
  return "";
}

struct HttpConnection::Impl {
  std::uint16_t port;
  net::io_context ioc;
  std::optional<tcp::socket> socket;
  beast::flat_buffer buffer;
};

HttpConnection::HttpConnection(std::uint16_t port) : impl_(std::make_unique<Impl>()) { impl_->port = port; }

HttpConnection::~HttpConnection() {
  if (!impl_->socket) return;
  beast::error_code ec;
  impl_->socket->shutdown(tcp::socket::shutdown_both, ec);
}

HttpReply HttpConnection::request(const std::string& method, const std::string& target, const std::string& body,
                                  const Headers& headers) {
  bhttp::request<bhttp::string_body> req(bhttp::string_to_verb(method), target, 11);
  req.set(bhttp::field::host, "127.0.0.1:" + std::to_string(impl_->port));
  for (const auto& [k, v] : headers) req.set(k, v);
  if (!body.empty() || method == "POST") {
    req.body() = body;
    if (req[bhttp::field::content_type].empty()) req.set(bhttp::field::content_type, "application/json");
  }
  req.prepare_payload();
  for (int attempt = 0;; ++attempt) {
    const bool fresh = !impl_->socket;
    if (fresh) {
      impl_->socket.emplace(impl_->ioc);
      impl_->socket->connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), impl_->port));
      set_timeout(*impl_->socket, std::chrono::seconds(60));
      impl_->buffer.clear();
    }
    try {
      // A server may answer (413) and close before the whole body is sent: read the answer anyway.
      beast::error_code write_ec;
      bhttp::write(*impl_->socket, req, write_ec);
      bhttp::response_parser<bhttp::string_body> parser;
      parser.body_limit(1ull << 30);
      bhttp::read(*impl_->socket, impl_->buffer, parser);
      HttpReply r;
      r.status = static_cast<int>(parser.get().result_int());
      r.body = parser.get().body();
      for (const auto& f : parser.get()) r.headers.emplace_back(std::string(f.name_string()), std::string(f.value()));
      if (!parser.get().keep_alive()) impl_->socket.reset();
      return r;
    } catch (const boost::system::system_error&) {
      impl_->socket.reset();
      if (fresh || attempt > 0) throw;  // a kept-alive connection the server had closed: one retry
    }
  }
}

HttpReply http_request(std::uint16_t port, const std::string& method, const std::string& target, const std::string& body,
                       const Headers& headers) {
  return HttpConnection(port).request(method, target, body, headers);
}

HttpReply http_get(std::uint16_t port, const std::string& target, const Headers& headers) {
  return http_request(port, "GET", target, "", headers);
}

HttpReply http_post_json(std::uint16_t port, const std::string& target, const nlohmann::json& body, const Headers& headers) {
  return http_request(port, "POST", target, body.dump(), headers);
}

std::string WsMessage::type() const {
  if (binary) return "binary";
  const auto j = nlohmann::json::parse(data, nullptr, false);
  return j.is_object() && j.contains("type") && j["type"].is_string() ? j["type"].get<std::string>() : "";
}

struct WsClient::Impl {
  net::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
  beast::flat_buffer buffer;
  bool reading = false;  // a read is in flight (poll() may leave one)
  bool done = false;
  beast::error_code ec;
};

WsClient::WsClient(std::uint16_t port, const std::string& target, const Headers& headers, int receive_buffer)
    : impl_(std::make_unique<Impl>()) {
  auto& sock = impl_->ws.next_layer();
  sock.open(tcp::v4());
  if (receive_buffer > 0) sock.set_option(net::socket_base::receive_buffer_size(receive_buffer));
  sock.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  set_timeout(sock, std::chrono::seconds(30));
  impl_->ws.set_option(websocket::stream_base::decorator([headers](websocket::request_type& req) {
    for (const auto& [k, v] : headers) req.set(k, v);
  }));
  impl_->ws.read_message_max(64 << 20);
  impl_->ws.handshake("127.0.0.1:" + std::to_string(port), target);
}

WsClient::~WsClient() {
  beast::error_code ec;
  impl_->ws.next_layer().close(ec);
}

void WsClient::send(const nlohmann::json& message) { send_raw(message.dump()); }

void WsClient::send_raw(const std::string& text, bool binary) {
  impl_->ws.binary(binary);
  impl_->ws.write(net::buffer(text));
}

std::optional<WsMessage> WsClient::poll(std::chrono::milliseconds timeout) {
  // Asynchronous under a deadline: a blocking read would ignore socket timeouts. A read that
  // has not finished stays in flight for the next call.
  if (!impl_->reading) {
    impl_->buffer.consume(impl_->buffer.size());
    impl_->reading = true;
    impl_->done = false;
    impl_->ws.async_read(impl_->buffer, [impl = impl_.get()](beast::error_code e, std::size_t) {
      impl->ec = e;
      impl->done = true;
    });
  }
  impl_->ioc.restart();
  impl_->ioc.run_for(timeout);
  if (!impl_->done) return std::nullopt;
  impl_->reading = false;
  if (impl_->ec) throw std::runtime_error("websocket read: " + impl_->ec.message());
  WsMessage m;
  m.binary = impl_->ws.got_binary();
  m.data = beast::buffers_to_string(impl_->buffer.data());
  return m;
}

WsMessage WsClient::read(std::chrono::milliseconds timeout) {
  if (std::optional<WsMessage> m = poll(timeout)) return *std::move(m);
  beast::error_code ignored;
  impl_->ws.next_layer().close(ignored);
  impl_->ioc.restart();
  impl_->ioc.run();
  impl_->reading = false;
  throw std::runtime_error("websocket read: nothing within the deadline");
}

void WsClient::close() {
  beast::error_code ec;
  impl_->ws.close(websocket::close_code::normal, ec);
}

std::size_t resident_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  }
  return 0;
}

KeptUp read_a_live_simulation(std::uint16_t port, int frames) {
  WsClient reader(port);
  reader.read();
  reader.send({{"type", "simulate"}, {"map", "demo"}, {"start", {4, 11.5}}, {"goal", {76, 31.5}}, {"speed", 2}});
  reader.read_until("simulation", [](const WsMessage& m) {
    if (m.type() == "error") throw std::runtime_error("the simulation was refused: " + m.data);
  });
  KeptUp out;
  int last = -1;
  for (int seen = 0; seen < frames;) {
    const WsMessage m = reader.read(std::chrono::seconds(5));
    if (m.type() != "frame") continue;
    const int step = m.json()["step"].get<int>();
    out.gaps += last >= 0 && step != last + 1;
    last = step;
    ++seen;
    out.peak_rss = std::max(out.peak_rss, resident_bytes());
  }
  return out;
}

}  // namespace drift::test
