#include "server/ws/foxglove_session.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <nlohmann/json.hpp>

#include "engine/core/engine_error.hpp"
#include "server/codec/bounded_json.hpp"
#include "server/codec/json_text.hpp"
#include "server/foxglove/client_queue.hpp"
#include "server/foxglove/foxglove_hub.hpp"
#include "server/ws/websocket_options.hpp"

namespace drift::ws {

namespace beast = boost::beast;
namespace websocket = boost::beast::websocket;
namespace net = boost::asio;
using nlohmann::json;
using tcp = net::ip::tcp;

bool offers_foxglove_subprotocol(std::string_view header) {
  while (!header.empty()) {
    const std::size_t comma = header.find(',');
    std::string_view item = header.substr(0, comma);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    if (item == std::string_view(kFoxgloveSubprotocol)) return true;
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  return false;
}

namespace {

enum class StatusLevel { Info = 0, Warning = 1, Error = 2 };

// The ops a Foxglove client may send that need a capability this server does not offer.
constexpr std::string_view kUnsupportedOps[] = {
    "advertise",    "unadvertise",         "getParameters",       "setParameters", "subscribeParameterUpdates",
    "unsubscribeParameterUpdates", "subscribeConnectionGraph", "unsubscribeConnectionGraph", "fetchAsset"};

// A JSON number that is a whole uint32, or nullopt.
std::optional<std::uint32_t> as_u32(const json& j) {
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v <= 0xffffffffULL) return static_cast<std::uint32_t>(v);
  } else if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    if (v >= 0 && v <= 0xffffffffLL) return static_cast<std::uint32_t>(v);
  }
  return std::nullopt;
}

std::optional<std::uint32_t> field_u32(const json& object, const char* key) {
  if (!object.is_object()) return std::nullopt;
  const auto it = object.find(key);
  if (it == object.end()) return std::nullopt;
  return as_u32(*it);
}

class FoxgloveSession : public http::Connection,
                        public foxglove::HubClient,
                        public std::enable_shared_from_this<FoxgloveSession> {
 public:
  FoxgloveSession(tcp::socket socket, http::ServerContext& ctx)
      : ws_(std::move(socket)), ctx_(ctx), queue_(ctx.config.ws_queue_bytes), timer_(ws_.get_executor()) {}

  void run(beast::http::request<beast::http::empty_body> upgrade, beast::flat_buffer buffer) {
    buffer_ = std::move(buffer);
    set_server_options(ws_, ctx_.config.max_ws_message_bytes, kFoxgloveSubprotocol);
    ws_.async_accept(upgrade, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void shutdown() override {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      if (self->closed_ || self->shutting_down_) return;
      self->shutting_down_ = true;
      self->ctx_.foxglove.detach(self.get());
      self->ws_.async_close(websocket::close_code::going_away, [self](beast::error_code) { self->on_closed(); });
      self->timer_.expires_after(std::chrono::seconds(1));
      self->timer_.async_wait([self](beast::error_code) { self->on_closed(); });
    });
  }

  // HubClient: from any thread, under the hub's lock, so they only queue.
  void send_text(std::string text) override {
    if (queue_.push_control(std::move(text))) kick();
  }
  void send_binary(std::string bytes) override {
    const auto pushed = queue_.push_message(std::move(bytes));
    if (pushed.dropped) ctx_.metrics.foxglove_messages_dropped(1);
    if (pushed.start_writer) kick();
  }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) return;
    accepted_ = true;
    ctx_.ws_sessions++;
    ctx_.metrics.session_opened();
    ctx_.connections.add(shared_from_this());
    send_text(json{{"op", "serverInfo"},
                   {"name", "drift"},
                   {"capabilities", json::array()},
                   {"supportedEncodings", json::array()},
                   {"metadata", {{"topics", "/session/<id>/..., one set per live plan or simulation"}}},
                   {"sessionId", "client-" + ctx_.foxglove.next_session_id()}}
                  .dump());
    ctx_.foxglove.attach(shared_from_this());
    if (ctx_.stopping) return shutdown();
    read();
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec == websocket::error::message_too_big) {
      // Beast has already failed the stream with close code 1009 (too big): no status can follow.
      return on_closed();
    }
    if (ec) return on_closed();
    if (!ws_.got_text()) {
      status(StatusLevel::Error, "this server takes no binary messages (it offers no clientPublish or services)");
    } else {
      handle(beast::buffers_to_string(buffer_.data()));
    }
    buffer_.consume(buffer_.size());
    read();
  }

  void status(StatusLevel level, const std::string& message) {
    send_text(codec::json_text({{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}));
  }

  void handle(const std::string& text) {
    json m;
    try {
      m = codec::parse_bounded_json(text, ctx_.config.json);
    } catch (const EngineError& e) {
      return status(StatusLevel::Error, std::string("not a JSON op: ") + e.what());
    }
    if (!m.is_object() || !m.contains("op") || !m["op"].is_string()) {
      return status(StatusLevel::Error, "a client message is a JSON object with a string \"op\"");
    }
    const std::string op = m["op"].get<std::string>();
    std::vector<std::string> problems;
    if (op == "subscribe") {
      std::vector<std::pair<std::uint32_t, std::uint32_t>> subs;
      const json& list = m.value("subscriptions", json());
      if (!list.is_array()) return status(StatusLevel::Error, "subscribe: \"subscriptions\" must be an array");
      for (const json& s : list) {
        const auto id = field_u32(s, "id");
        const auto channel = field_u32(s, "channelId");
        if (!id || !channel) {
          problems.push_back("subscribe: each subscription is {\"id\": uint32, \"channelId\": uint32}");
          continue;
        }
        subs.emplace_back(*id, *channel);
      }
      for (std::string& p : ctx_.foxglove.subscribe(this, subs)) problems.push_back("subscribe: " + std::move(p));
    } else if (op == "unsubscribe") {
      std::vector<std::uint32_t> ids;
      const json& list = m.value("subscriptionIds", json());
      if (!list.is_array()) return status(StatusLevel::Error, "unsubscribe: \"subscriptionIds\" must be an array");
      for (const json& s : list) {
        if (const auto id = as_u32(s)) {
          ids.push_back(*id);
        } else {
          problems.push_back("unsubscribe: subscription ids are uint32");
        }
      }
      for (std::string& p : ctx_.foxglove.unsubscribe(this, ids)) problems.push_back("unsubscribe: " + std::move(p));
    } else if (std::find(std::begin(kUnsupportedOps), std::end(kUnsupportedOps), op) != std::end(kUnsupportedOps)) {
      problems.push_back("op '" + op + "' needs a capability this server does not offer");
    } else {
      problems.push_back("unknown op '" + op.substr(0, 64) + "'");
    }
    for (const std::string& p : problems) status(StatusLevel::Error, p);
  }

  void kick() {
    net::post(ws_.get_executor(), [self = shared_from_this()] { self->write_next(); });
  }

  void write_next() {
    if (closed_) return;
    if (queue_.overflowed()) {
      ctx_.foxglove.detach(this);
      queue_.close();
      ws_.async_close(websocket::close_reason(websocket::close_code::policy_error, "client too slow"),
                      [self = shared_from_this()](beast::error_code) { self->on_closed(); });
      return;
    }
    if (const std::uint64_t dropped = queue_.take_dropped()) {
      // The client learns of the gap (a status op, queued behind what is already waiting).
      status(StatusLevel::Warning, std::to_string(dropped) + " messages dropped: this client reads slower than they come");
    }
    auto m = queue_.pop();
    if (!m) return;
    writing_ = std::move(m->data);
    ws_.binary(m->binary);
    ws_.async_write(net::buffer(writing_), [self = shared_from_this(), binary = m->binary](beast::error_code ec, std::size_t) {
      if (ec) return self->on_closed();
      if (binary) self->ctx_.metrics.foxglove_messages_sent(1);
      self->write_next();
    });
  }

  void on_closed() {
    if (closed_) return;
    closed_ = true;
    ctx_.foxglove.detach(this);
    queue_.close();
    timer_.cancel();
    if (accepted_) ctx_.ws_sessions--;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

  websocket::stream<beast::tcp_stream> ws_;
  http::ServerContext& ctx_;
  beast::flat_buffer buffer_;
  foxglove::ClientQueue queue_;
  net::steady_timer timer_;
  std::string writing_;
  bool accepted_ = false, closed_ = false, shutting_down_ = false;
};

}  // namespace

void start_foxglove_session(tcp::socket socket, beast::http::request<beast::http::empty_body> upgrade,
                            beast::flat_buffer buffer, http::ServerContext& ctx) {
  std::make_shared<FoxgloveSession>(std::move(socket), ctx)->run(std::move(upgrade), std::move(buffer));
}

}  // namespace drift::ws
