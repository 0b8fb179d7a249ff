#pragma once
// The one small blocking HTTP and WebSocket client over loopback (Boost.Beast), for the
// server tests and the load and soak clients in bench/. Every read has a deadline, so a
// misbehaving server fails a test instead of hanging it.
#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace drift::test {

using Headers = std::vector<std::pair<std::string, std::string>>;
// The header of a binary body (an upload of a map image or a cloud).
inline const Headers kBinary = {{"Content-Type", "application/octet-stream"}};

struct HttpReply {
  int status = 0;
  std::string body;
  Headers headers;
  std::string header(const std::string& name) const;
  nlohmann::json json() const { return nlohmann::json::parse(body); }
};

// One keep-alive HTTP connection, opened on the first request and again (once per request)
// when the server has closed it. A POST body is JSON unless the headers say otherwise.
class HttpConnection {
 public:
  explicit HttpConnection(std::uint16_t port);
  ~HttpConnection();
  HttpReply request(const std::string& method, const std::string& target, const std::string& body = "",
                    const Headers& headers = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One request on a connection of its own.
HttpReply http_request(std::uint16_t port, const std::string& method, const std::string& target,
                       const std::string& body = "", const Headers& headers = {});
HttpReply http_get(std::uint16_t port, const std::string& target, const Headers& headers = {});
HttpReply http_post_json(std::uint16_t port, const std::string& target, const nlohmann::json& body,
                         const Headers& headers = {});

struct WsMessage {
  bool binary = false;
  std::string data;
  nlohmann::json json() const { return nlohmann::json::parse(data); }
  std::string type() const;  // the "type" of a text message; "binary" for binary ones
};

class WsClient {
 public:
  // receive_buffer > 0 shrinks the socket's receive buffer (a slow client's backlog shows sooner).
  WsClient(std::uint16_t port, const std::string& target = "/api/v1/ws", const Headers& headers = {},
           int receive_buffer = 0);
  ~WsClient();
  void send(const nlohmann::json& message);
  void send_raw(const std::string& text, bool binary = false);
  // Throws std::runtime_error when nothing arrives in time (and closes the socket) or the
  // socket closed.
  WsMessage read(std::chrono::milliseconds timeout = std::chrono::seconds(30));
  // The next message if one arrives in time; otherwise nothing, and the socket stays open.
  std::optional<WsMessage> poll(std::chrono::milliseconds timeout);
  // Reads until a text message of this type; the others are handed to `seen`.
  template <class Fn>
  WsMessage read_until(const std::string& type, Fn seen, std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      WsMessage m = read(left.count() > 0 ? left : std::chrono::milliseconds(1));
      if (!m.binary && m.type() == type) return m;
      seen(m);
    }
  }
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Resident memory of this process [bytes], from /proc/self/status.
std::size_t resident_bytes();

// A client that keeps up: a new session runs demo at 20 frames a second (speed 2) and
// reads `frames` frames. The steps it missed (0 when none was merged away) and the peak
// resident memory meanwhile.
struct KeptUp {
  int gaps = 0;
  std::size_t peak_rss = 0;
};
KeptUp read_a_live_simulation(std::uint16_t port, int frames = 100);

}  // namespace drift::test
