#include "server/http/http_session.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <filesystem>
#include <optional>

#include "server/app/api_error.hpp"
#include "engine/core/file_io.hpp"
#include "server/app/random_id.hpp"
#include "server/ws/foxglove_session.hpp"
#include "server/ws/ws_session.hpp"

namespace drift::http {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace net = boost::asio;
namespace fs = std::filesystem;
using tcp = net::ip::tcp;

bool token_matches(const std::string& presented, const std::string& expected) {
  unsigned diff = presented.size() == expected.size() ? 0u : 1u;
  for (std::size_t i = 0; i < presented.size(); ++i) {
    diff |= static_cast<unsigned>(presented[i] ^ expected[i % (expected.empty() ? 1 : expected.size())]);
  }
  return diff == 0 && !expected.empty();
}

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kUploadReadBytes = 1 << 20;  // room for each read of an upload's body

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string upload_name() {
  // Named by its writer: a replica's start-up clean-up leaves a live one's upload alone.
  return writer_tag() + "-upload-" + app::random_hex_id() + ".part";
}

class HttpSession : public Connection, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, ServerContext& ctx) : stream_(std::move(socket)), ctx_(ctx) {}

  void start() {
    ctx_.connections.add(shared_from_this());
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read_header(); });
  }

  void shutdown() override {
    net::post(stream_.get_executor(), [self = shared_from_this()] {
      self->stopping_ = true;
      // Idle between requests: nothing to finish, so close now.
      if (self->idle_) {
        beast::error_code ec;
        self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
        self->stream_.close();
      }
    });
  }

 private:
  void read_header() {
    if (stopping_) return close();
    idle_ = true;
    header_.emplace();
    header_->header_limit(16 * 1024);
    header_->body_limit(std::max<std::uint64_t>(ctx_.config.max_upload_bytes, ctx_.config.json.max_bytes));  // each body parser narrows it
    stream_.expires_after(seconds(ctx_.config.header_timeout_s));
    bhttp::async_read_header(stream_, buffer_, *header_,
                             [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_header(ec); });
  }

  void on_header(beast::error_code ec) {
    idle_ = false;
    started_ = Clock::now();
    if (ec == bhttp::error::end_of_stream || ec == beast::error::timeout || ec == net::error::operation_aborted ||
        ec == net::error::connection_reset || ec == net::error::eof) {
      return close();
    }
    if (ec == bhttp::error::body_limit) {
      // The header declared a body larger than anything this server takes.
      method_ = "?";
      path_ = "?";
      return respond(error_response(413, "too_large", "the declared body is over the server's limit"), true);
    }
    if (ec) {
      method_ = "?";
      path_ = "?";
      const int status = ec == bhttp::error::header_limit ? 431 : 400;
      return respond(error_response(status, status == 431 ? "header_too_large" : "bad_request",
                                    "malformed HTTP request: " + ec.message()),
                     true);
    }
    auto& req = header_->get();
    method_ = std::string(req.method_string());
    keep_alive_ = req.keep_alive();
    try {
      target_ = parse_target(std::string_view(req.target().data(), req.target().size()));
    } catch (const app::ApiError& e) {
      path_ = "?";
      return respond(error_response(e.status(), e.code(), e.what()), true);
    }
    path_ = target_.path.substr(0, 256);
    route_ = route_pattern(method_, target_);
    const bool guarded = route_ != "static";
    const bool is_ws = (target_.path == "/api/v1/ws" || target_.path == "/api/v1/foxglove") && beast::websocket::is_upgrade(req);
    if (guarded && !ctx_.config.token.empty()) {
      std::string presented;
      const auto auth = req[bhttp::field::authorization];
      if (auth.size() > 7 && auth.substr(0, 7) == "Bearer ") presented = std::string(auth.substr(7));
      if (presented.empty() && is_ws) presented = target_.param("token").value_or("");
      if (!token_matches(presented, ctx_.config.token)) {
        ApiResponse r = error_response(401, "unauthorized", "this server needs 'Authorization: Bearer <token>'");
        r.headers.emplace_back("WWW-Authenticate", "Bearer");
        return respond(std::move(r), has_body());
      }
    }
    if (is_ws) return upgrade();
    if (req[bhttp::field::expect] == "100-continue") {
      // Clients wait for this before sending a large body.
      auto cont = std::make_shared<bhttp::response<bhttp::empty_body>>(bhttp::status::continue_, req.version());
      bhttp::async_write(stream_, *cont, [self = shared_from_this(), cont](beast::error_code e, std::size_t) {
        if (e) return self->close();
        self->read_body();
      });
      return;
    }
    read_body();
  }

  bool has_body() const {
    const auto& p = *header_;
    return p.chunked() || (p.content_length() && *p.content_length() > 0);
  }

  void read_body() {
    if (is_upload(method_, target_)) return read_upload();
    string_.emplace(std::move(*header_));
    string_->body_limit(ctx_.config.json.max_bytes);
    stream_.expires_after(seconds(ctx_.config.body_timeout_s));
    bhttp::async_read(stream_, buffer_, *string_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec == bhttp::error::body_limit) {
        return self->respond(error_response(413, "too_large",
                                            "the body is over " + std::to_string(self->ctx_.config.json.max_bytes) +
                                                " bytes"),
                             true);
      }
      if (ec) return self->close();
      ApiRequest r;
      r.method = self->method_;
      r.target = self->target_;
      r.body = std::move(self->string_->get().body());
      r.if_none_match = std::string(self->string_->get()[bhttp::field::if_none_match]);
      self->dispatch(std::move(r));
    });
  }

  void read_upload() {
    const std::uint64_t limit = ctx_.config.max_upload_bytes;
    if (header_->content_length() && *header_->content_length() > limit) {
      return respond(error_response(413, "too_large", "the upload is over the limit of " + std::to_string(limit >> 20) + " MiB"),
                     true);
    }
    file_.emplace(std::move(*header_));
    file_->body_limit(limit);
    upload_ = ctx_.store.incoming_dir() / upload_name();
    beast::error_code ec;
    file_->get().body().open(upload_.c_str(), beast::file_mode::write, ec);
    if (ec) return respond(error_response(500, "io_error", "cannot store the upload: " + ec.message()), true);
    // An empty upload has no body to read: the API answers it (as a bad file) at once.
    if (file_->is_done()) return finish_upload();
    // Beast reads what the buffer has room for, at least 512 bytes: left at the header's
    // size, a 1.6 GB upload took 3 M reads and 37 s on loopback.
    buffer_.reserve(kUploadReadBytes);
    read_upload_chunk();
  }

  void read_upload_chunk() {
    // The deadline is per chunk: a large upload may take long, a stalled one may not.
    stream_.expires_after(seconds(ctx_.config.body_timeout_s));
    bhttp::async_read_some(stream_, buffer_, *file_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec == bhttp::error::body_limit) {
        self->drop_upload();
        return self->respond(error_response(413, "too_large",
                                            "the upload is over the limit of " +
                                                std::to_string(self->ctx_.config.max_upload_bytes >> 20) + " MiB"),
                             true);
      }
      if (ec) {
        self->drop_upload();
        return self->close();
      }
      if (!self->file_->is_done()) return self->read_upload_chunk();
      self->finish_upload();
    });
  }

  void finish_upload() {
    beast::error_code close_ec;
    file_->get().body().file().close(close_ec);
    buffer_.shrink_to_fit();  // the reads' room goes back: a kept-alive connection needs little
    ApiRequest r;
    r.method = method_;
    r.target = target_;
    r.upload = upload_;
    std::error_code fec;
    r.upload_bytes = fs::file_size(upload_, fec);
    upload_.clear();  // the API owns the file now
    dispatch(std::move(r));
  }

  void drop_upload() {
    if (upload_.empty()) return;
    beast::error_code ec;
    if (file_) file_->get().body().file().close(ec);
    std::error_code fec;
    fs::remove(upload_, fec);
    upload_.clear();
  }

  void dispatch(ApiRequest r) {
    stream_.expires_never();  // the engine may take a while; the budgets bound it
    ctx_.api.handle(std::move(r), [self = shared_from_this()](ApiResponse res) {
      net::post(self->stream_.get_executor(),
                [self, res = std::move(res)]() mutable { self->respond(std::move(res), false); });
    });
  }

  void respond(ApiResponse r, bool close_after) {
    auto res = std::make_shared<bhttp::response<bhttp::string_body>>(static_cast<bhttp::status>(r.status), 11);
    res->set(bhttp::field::server, "drift");
    if (r.status != 304) res->set(bhttp::field::content_type, r.content_type);
    for (const auto& [k, v] : r.headers) res->set(k, v);
    const bool close = close_after || !keep_alive_ || stopping_;
    res->keep_alive(!close);
    const std::size_t bytes = r.body.size();
    if (method_ != "HEAD") res->body() = std::move(r.body);
    res->prepare_payload();
    if (method_ == "HEAD") res->content_length(bytes);
    // Counted before the write: a client that reads the answer and asks /metrics at once
    // must find its request there.
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - started_).count();
    ctx_.metrics.record_request(route_, method_, r.status, ms / 1000.0);
    log_line(ctx_, method_, path_, r.status, bytes, ms);
    stream_.expires_after(seconds(ctx_.config.body_timeout_s));
    bhttp::async_write(stream_, *res, [self = shared_from_this(), res, close](beast::error_code ec, std::size_t) {
      if (ec || close) return self->close();
      self->buffer_.consume(0);
      self->string_.reset();
      self->file_.reset();
      self->read_header();
    });
  }

  void upgrade() {
    auto& req = header_->get();
    const std::string origin(req[bhttp::field::origin]), host(req[bhttp::field::host]);
    if (!app::origin_allowed(ctx_.config, origin, host)) {
      return respond(error_response(403, "forbidden_origin",
                                    "WebSocket upgrades are only accepted from this server's own page, or an origin "
                                    "given to drift serve --allow-origin"),
                     true);
    }
    if (ctx_.ws_sessions.load() >= ctx_.config.max_sessions) {
      return respond(error_response(503, "busy", "too many WebSocket sessions"), true);
    }
    const bool foxglove = target_.path == "/api/v1/foxglove";
    if (foxglove && !ws::offers_foxglove_subprotocol(std::string(req[bhttp::field::sec_websocket_protocol]))) {
      return respond(error_response(400, "invalid_argument",
                                    "/api/v1/foxglove speaks the subprotocol foxglove.websocket.v1: offer it in Sec-WebSocket-Protocol"),
                     true);
    }
    ctx_.metrics.record_request(route_, method_, 101, 0.0);
    log_line(ctx_, method_, path_, 101, 0, std::chrono::duration<double, std::milli>(Clock::now() - started_).count());
    stream_.expires_never();
    if (foxglove) return ws::start_foxglove_session(stream_.release_socket(), header_->release(), std::move(buffer_), ctx_);
    ws::start_ws_session(stream_.release_socket(), header_->release(), std::move(buffer_), ctx_);
  }

  void close() {
    drop_upload();
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.close();
  }

  beast::tcp_stream stream_;
  ServerContext& ctx_;
  beast::flat_buffer buffer_;
  std::optional<bhttp::request_parser<bhttp::empty_body>> header_;
  std::optional<bhttp::request_parser<bhttp::string_body>> string_;
  std::optional<bhttp::request_parser<bhttp::file_body>> file_;
  fs::path upload_;
  HttpTarget target_;
  std::string method_, path_, route_ = "unknown";
  bool keep_alive_ = true, stopping_ = false, idle_ = false;
  Clock::time_point started_ = Clock::now();
};

}  // namespace

void start_http_session(tcp::socket socket, ServerContext& ctx) {
  std::make_shared<HttpSession>(std::move(socket), ctx)->start();
}

}  // namespace drift::http
