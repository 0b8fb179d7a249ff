#include "server/ws/ws_session.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <optional>

#include "engine/core/cancel_token.hpp"
#include "server/app/api_error.hpp"
#include "server/codec/ws_messages.hpp"
#include "server/foxglove/foxglove_hub.hpp"
#include "server/ws/outgoing_queue.hpp"
#include "server/ws/plan_stream.hpp"
#include "server/ws/session_output.hpp"
#include "server/ws/sim_pacer.hpp"
#include "server/ws/sim_run.hpp"
#include "server/ws/websocket_options.hpp"
#include "server/ws/ws_command.hpp"

namespace drift::ws {

namespace beast = boost::beast;
namespace websocket = boost::beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Clock = SimPacer::Clock;

namespace {

class WsSession : public http::Connection, public SessionOutput, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, http::ServerContext& ctx)
      : ws_(std::move(socket)),
        ctx_(ctx),
        queue_(ctx.config.ws_queue_bytes),
        timer_(ws_.get_executor()),
        session_id_(ctx.foxglove.next_session_id()) {}

  void run(beast::http::request<beast::http::empty_body> upgrade, beast::flat_buffer buffer) {
    buffer_ = std::move(buffer);
    set_server_options(ws_, ctx_.config.max_ws_message_bytes);
    ws_.async_accept(upgrade, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void shutdown() override {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      if (self->closed_ || self->shutting_down_) return;
      self->shutting_down_ = true;
      self->stop_jobs();
      self->ws_.async_close(websocket::close_code::going_away, [self](beast::error_code) { self->on_closed(); });
      // A client that does not answer the close gets a second, then the socket goes.
      self->timer_.expires_after(std::chrono::seconds(1));
      self->timer_.async_wait([self](beast::error_code) { self->on_closed(); });
    });
  }

 private:
  // --- the socket -------------------------------------------------------------------------
  void on_accept(beast::error_code ec) {
    if (ec) return;
    accepted_ = true;
    ctx_.ws_sessions++;
    ctx_.metrics.session_opened();
    ctx_.connections.add(shared_from_this());
    send(codec::hello_message(session_id_, "/api/v1/foxglove", foxglove::session_prefix(session_id_),
                              {ctx_.config.max_ws_message_bytes, ctx_.config.budget.max_obstacles, kMaxSpeed}));
    if (ctx_.stopping) return shutdown();
    read();
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec == websocket::error::message_too_big) {
      send_error("", "too_large", "a message is limited to " + std::to_string(ctx_.config.max_ws_message_bytes) + " bytes");
      ws_.async_close(websocket::close_code::too_big, [self = shared_from_this()](beast::error_code) { self->on_closed(); });
      return;
    }
    if (ec) return on_closed();
    if (!ws_.got_text()) {
      send_error("", "invalid_format", "commands are JSON text messages, not binary");
    } else {
      handle(beast::buffers_to_string(buffer_.data()));
    }
    buffer_.consume(buffer_.size());
    read();
  }

  // SessionOutput, from any thread.
  void send(std::string text) override {
    if (queue_.push_text(std::move(text))) kick();
  }
  void send_search(std::span<const Cell> opened, std::span<const Cell> closed, int grid_width) override {
    if (queue_.push_search(opened, closed, grid_width)) kick();
  }
  void send_frame(std::string text) override {
    if (queue_.push_frame(std::move(text))) kick();
  }
  void send_error(const std::string& ref, const std::string& code, const std::string& message) {
    send(codec::error_message(ref, code, message));
  }
  void kick() {
    net::post(ws_.get_executor(), [self = shared_from_this()] { self->write_next(); });
  }

  void write_next() {
    if (closed_) return;
    if (queue_.overflowed()) {
      stop_jobs();
      queue_.close();
      ws_.async_close(websocket::close_reason(websocket::close_code::policy_error, "client too slow"),
                      [self = shared_from_this()](beast::error_code) { self->on_closed(); });
      return;
    }
    auto m = queue_.pop();
    if (!m) return;
    writing_ = std::move(m->data);
    const MessageKind kind = m->kind;
    ws_.binary(m->binary);
    ws_.async_write(net::buffer(writing_), [self = shared_from_this(), kind](beast::error_code ec, std::size_t) {
      if (ec) return self->on_closed();
      if (kind == MessageKind::Frame) self->ctx_.metrics.frame_sent();
      if (kind == MessageKind::Search) self->ctx_.metrics.search_batch_sent();
      self->write_next();
    });
  }

  void on_closed() {
    if (closed_) return;
    closed_ = true;
    stop_jobs();
    queue_.close();
    const auto stats = queue_.stats();
    for (std::uint64_t i = 0; i < stats.frames_coalesced; ++i) ctx_.metrics.frame_coalesced();
    for (std::uint64_t i = 0; i < stats.batches_merged; ++i) ctx_.metrics.search_batch_merged();
    if (accepted_) ctx_.ws_sessions--;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

  void stop_jobs() {
    if (cancel_) cancel_->cancel();
    if (sim_) sim_->cancel();
    timer_.cancel();
    sim_.reset();
    pacer_.reset();
    job_ = Job::None;
  }

  // --- commands ---------------------------------------------------------------------------
  void handle(const std::string& text) {
    WsCommand c;
    try {
      c = decode_ws_command(text, ctx_.config.json, ctx_.config.budget);
    } catch (...) {
      return send(current_error_message(""));
    }
    try {
      dispatch(c);
    } catch (...) {
      send(current_error_message(c.ref));
    }
  }

  void ack(const WsCommand& c, const nlohmann::json& extra = nullptr) { send(codec::ack_message(to_string(c.type), c.ref, extra)); }

  void dispatch(const WsCommand& c) {
    const bool sim_running = job_ == Job::Simulate;
    auto need_sim = [&] {
      if (!sim_running) throw app::ApiError(409, "conflict", std::string(to_string(c.type)) + " needs a running simulation");
    };
    switch (c.type) {
      case CommandType::Plan:
      case CommandType::Simulate:
        if (job_ != Job::None) throw app::ApiError(409, "busy", "this session is running a job; cancel it first");
        return c.type == CommandType::Plan ? start_plan(c) : start_simulation(c);
      case CommandType::Pause:
        need_sim();
        pacer_->pause();
        timer_.cancel();
        return ack(c);
      case CommandType::Resume:
        need_sim();
        act(pacer_->resume(Clock::now()));
        return ack(c);
      case CommandType::Step:
        need_sim();
        if (!pacer_->paused()) throw app::ApiError(409, "conflict", "step works while paused");
        act(pacer_->step());
        return ack(c);
      case CommandType::SetSpeed:
        if (sim_running) act(pacer_->set_speed(c.speed, Clock::now()));
        return ack(c, {{"speed", c.speed}});
      case CommandType::AddObstacle:
      case CommandType::MoveObstacle:
      case CommandType::RemoveObstacle:
        need_sim();
        if (!pacer_->ready()) throw app::ApiError(409, "conflict", "the simulation is still being set up");
        return edit_obstacles(c);
      case CommandType::Cancel:
        if (job_ == Job::Plan && cancel_) cancel_->cancel();
        if (job_ == Job::Simulate) {
          auto run = sim_;
          const bool ready = pacer_->ready();
          stop_jobs();
          if (!ready) {
            send(codec::simulate_done_message("", "cancelled", nullptr));
          } else if (run) {
            ctx_.pool.submit_task([self = shared_from_this(), run] { self->send(run->cancelled_message()); });
          }
        }
        return ack(c);
    }
  }

  // --- plan ---------------------------------------------------------------------------------
  void start_plan(const WsCommand& c) {
    ctx_.store.info(c.plan.map);
    auto cancel = std::make_shared<CancelToken>();
    ctx_.pool.submit_job([self = shared_from_this(), cancel, pr = c.plan, ref = c.ref] {
      std::string done = run_plan(self->ctx_, self->session_id_, pr, ref, *cancel, *self);
      // The session is free again before the client can read "done" and send its next job.
      net::post(self->ws_.get_executor(), [self, cancel, done = std::move(done)] {
        if (self->cancel_ == cancel) {
          self->job_ = Job::None;
          self->cancel_.reset();
        }
        self->send(done);
      });
    });
    job_ = Job::Plan;
    cancel_ = cancel;
  }

  // --- simulation ---------------------------------------------------------------------------
  void start_simulation(const WsCommand& c) {
    ctx_.store.info(c.simulate.map);
    auto run = std::make_shared<SimRun>(ctx_, session_id_, c.simulate, c.ref);
    ctx_.pool.submit_job([self = shared_from_this(), run, ref = c.ref] {
      try {
        if (!run->set_up(*self)) return;
        net::post(self->ws_.get_executor(), [self, run] {
          if (self->sim_ == run && !self->closed_) self->act(self->pacer_->set_up(Clock::now()));
        });
      } catch (...) {
        self->send(current_error_message(ref));
        net::post(self->ws_.get_executor(), [self, run] {
          if (self->sim_ == run) self->stop_jobs();
          self->send(codec::simulate_done_message("", "error", nullptr));
        });
      }
    });
    job_ = Job::Simulate;
    sim_ = run;
    pacer_.emplace(c.simulate.params.robot.dt, c.speed);
  }

  // Does what the pacer says: a step now, or a wait for its time.
  void act(SimPacer::Action a) {
    if (closed_) return;
    if (a == SimPacer::Action::Wait) {
      timer_.expires_at(pacer_->due());
      timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
        if (!ec && self->pacer_ && !self->closed_) self->act(self->pacer_->timer(Clock::now()));
      });
    } else if (a == SimPacer::Action::Step) {
      do_step();
    }
  }

  void do_step() {
    auto run = sim_;
    ctx_.pool.submit_task([self = shared_from_this(), run] {
      std::optional<std::string> done = run->step(*self);
      net::post(self->ws_.get_executor(), [self, run, done = std::move(done)] {
        if (self->sim_ != run) return;  // cancelled meanwhile
        if (done) {
          self->sim_.reset();
          self->pacer_.reset();
          self->job_ = Job::None;
          self->send(*done);  // after the session is free for the next job
          return;
        }
        self->act(self->pacer_->stepped(Clock::now()));
      });
    });
  }

  void edit_obstacles(const WsCommand& c) {
    ctx_.pool.submit_task([self = shared_from_this(), run = sim_, c] { run->edit(c, *self); });
  }

  enum class Job { None, Plan, Simulate };

  websocket::stream<beast::tcp_stream> ws_;
  http::ServerContext& ctx_;
  beast::flat_buffer buffer_;
  OutgoingQueue queue_;
  net::steady_timer timer_;
  std::string writing_;
  bool accepted_ = false, closed_ = false, shutting_down_ = false;
  Job job_ = Job::None;
  std::shared_ptr<CancelToken> cancel_;
  std::shared_ptr<SimRun> sim_;
  std::optional<SimPacer> pacer_;  // while a simulation runs
  const std::string session_id_;  // its Foxglove topics: /session/<id>/...
};

}  // namespace

void start_ws_session(tcp::socket socket, beast::http::request<beast::http::empty_body> upgrade,
                      beast::flat_buffer buffer, http::ServerContext& ctx) {
  std::make_shared<WsSession>(std::move(socket), ctx)->run(std::move(upgrade), std::move(buffer));
}

}  // namespace drift::ws
