#include "server/ws/ws_session.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>

#include "engine/core/cancel_token.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/nav/simulation.hpp"
#include "server/app/api_error.hpp"
#include "server/app/planner_cache.hpp"
#include "server/codec/engine_json.hpp"
#include "server/codec/request_json.hpp"
#include "server/codec/robot_json.hpp"
#include "server/codec/sim_json.hpp"
#include "server/foxglove/foxglove_hub.hpp"
#include "server/ws/outgoing_queue.hpp"
#include "server/ws/websocket_options.hpp"
#include "server/ws/ws_command.hpp"

namespace drift::ws {

namespace beast = boost::beast;
namespace websocket = boost::beast::websocket;
namespace net = boost::asio;
using nlohmann::json;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json points_json(std::span<const Point2> pts) {
  json out = json::array();
  for (const Point2& p : pts) out.push_back({p.x, p.y});
  return out;
}

json with_ref(json m, const std::string& ref) {
  if (!ref.empty()) m["ref"] = ref;
  return m;
}

json error_message(const std::string& ref, const std::string& code, const std::string& message) {
  return with_ref({{"type", "error"}, {"error", {{"code", code}, {"message", message}}}}, ref);
}

// The failure being handled as its error message, with the code the REST API would give
// (call inside a catch block).
json current_error_message(const std::string& ref) {
  const app::ApiError a = app::current_api_error();
  return error_message(ref, a.code(), a.what());
}

// A simulation a session drives: the worker that steps it holds the mutex.
struct SimRun {
  std::mutex m;
  std::atomic<bool> cancelled{false};
  std::shared_ptr<const PlanningMap> map;
  std::unique_ptr<Simulation> sim;
  bool candidates = false;
  int path_version = 0;
  std::string ref;
  // Its Foxglove channels, for as long as it runs (the publisher is used under m).
  std::unique_ptr<foxglove::HubSink> channels;
  std::unique_ptr<foxglove::RunPublisher> foxglove;
};

class WsSession : public http::Connection, public std::enable_shared_from_this<WsSession> {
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
    send({{"type", "hello"},
          {"protocol", 1},
          {"session", session_id_},
          {"foxglove", {{"path", "/api/v1/foxglove"}, {"topics", foxglove::session_prefix(session_id_)}}},
          {"limits",
           {{"max_message_bytes", ctx_.config.max_ws_message_bytes},
            {"max_obstacles", ctx_.config.budget.max_obstacles},
            {"max_speed", kMaxSpeed}}}});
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

  // From any thread.
  void send(const json& j) {
    if (queue_.push_text(dump(j))) kick();
  }
  void send_error(const std::string& ref, const std::string& code, const std::string& message) {
    send(error_message(ref, code, message));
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
    if (sim_) sim_->cancelled = true;
    timer_.cancel();
    sim_.reset();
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

  void ack(const WsCommand& c, json extra = json::object()) {
    extra["type"] = "ack";
    extra["command"] = to_string(c.type);
    if (!c.ref.empty()) extra["ref"] = c.ref;
    send(extra);
  }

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
        paused_ = true;
        timer_.cancel();
        return ack(c);
      case CommandType::Resume:
        need_sim();
        if (paused_) {
          paused_ = false;
          pending_steps_ = 0;
          next_due_ = Clock::now();
          tick();
        }
        return ack(c);
      case CommandType::Step:
        need_sim();
        if (!paused_) throw app::ApiError(409, "conflict", "step works while paused");
        ++pending_steps_;  // steps asked for while one runs are run after it
        if (sim_ready_ && !step_in_flight_) {
          --pending_steps_;
          do_step();
        }
        return ack(c);
      case CommandType::SetSpeed:
        speed_ = c.speed;
        if (sim_running && !paused_ && sim_ready_ && !step_in_flight_) {
          next_due_ = Clock::now();
          tick();
        }
        return ack(c, {{"speed", speed_}});
      case CommandType::AddObstacle:
      case CommandType::MoveObstacle:
      case CommandType::RemoveObstacle:
        need_sim();
        if (!sim_ready_) throw app::ApiError(409, "conflict", "the simulation is still being set up");
        return edit_obstacles(c);
      case CommandType::Cancel:
        if (job_ == Job::Plan && cancel_) cancel_->cancel();
        if (job_ == Job::Simulate) {
          auto run = sim_;
          stop_jobs();
          if (!sim_ready_) {
             send({{"type", "done"}, {"job", "simulate"}, {"status", "cancelled"}});
          } else if (run) {
            ctx_.pool.submit_task([self = shared_from_this(), run] {
              std::lock_guard lock(run->m);
              self->send({{"type", "done"}, {"job", "simulate"}, {"status", "cancelled"},
                          {"metrics", codec::to_json(run->sim->metrics())}});
            });
          }
        }
        return ack(c);
    }
  }

  // --- plan ---------------------------------------------------------------------------------
  class SearchStream : public SearchObserver {
   public:
    SearchStream(WsSession& s, int width, foxglove::RunPublisher& fox) : s_(s), width_(width), fox_(fox) {}
    void on_batch(std::span<const Cell> opened, std::span<const Cell> closed) override {
      if (s_.queue_.push_search(opened, closed, width_)) s_.kick();
      fox_.on_batch(opened, closed);
    }

   private:
    WsSession& s_;
    int width_;
    foxglove::RunPublisher& fox_;
  };

  class SmoothingStream : public SmoothingObserver {
   public:
    SmoothingStream(WsSession& s, foxglove::RunPublisher& fox) : s_(s), fox_(fox) {}
    void on_raw(std::span<const Point2> raw) override {
      s_.send({{"type", "smoothing"}, {"phase", "raw"}, {"points", points_json(raw)}});
      fox_.on_raw(raw);
    }
    void on_candidate(std::span<const Point2> curve, int degree, double s, bool within, bool free) override {
      s_.send({{"type", "smoothing"}, {"phase", "candidate"}, {"degree", degree}, {"s", s},
               {"within_deviation", within}, {"collision_free", free}, {"points", points_json(curve)}});
      fox_.on_candidate(curve, degree, s, within, free);
    }
    void on_result(std::span<const Point2> path, bool smoothed) override {
      s_.send({{"type", "smoothing"}, {"phase", "result"}, {"smoothed", smoothed}, {"points", points_json(path)}});
      fox_.on_result(path, smoothed);
    }

   private:
    WsSession& s_;
    foxglove::RunPublisher& fox_;
  };

  void start_plan(const WsCommand& c) {
    ctx_.store.info(c.plan.map);
    auto cancel = std::make_shared<CancelToken>();
    const codec::PlanRequest pr = c.plan;
    const std::string ref = c.ref;
    ctx_.pool.submit_job([self = shared_from_this(), cancel, pr, ref] {
      json done = {{"type", "done"}, {"job", "plan"}};
      if (!ref.empty()) done["ref"] = ref;
      // The plan's Foxglove channels live while it runs.
      foxglove::HubSink channels(self->ctx_.foxglove, self->session_id_, foxglove::plan_topics());
      foxglove::RunPublisher fox(channels);
      try {
        const PlanningMapParams mp = PlanningMapParams::for_robot(pr.robot);
        self->send({{"type", "progress"}, {"stage", "loading map"}, {"fraction", 0.0}});
        const auto map = self->ctx_.store.planning_map(pr.map, mp);
        const OccupancyGrid& g = map->grid();
        self->send({{"type", "plan_started"}, {"map", pr.map}, {"width", g.width()}, {"height", g.height()},
                    {"resolution", g.resolution()}, {"origin", {g.origin().x, g.origin().y}}});
        fox.map(*map);
        SearchStream search(*self, g.width(), fox);
        SmoothingStream smoothing(*self, fox);
        const Route route = app::plan_request(self->ctx_.store, map, pr, {&search, &smoothing}, cancel.get());
        done["status"] = to_string(route.search.status);
        done["counters"] = codec::to_json(route.search.counters);
        fox.log(route.search.status == SearchStatus::Found ? foxglove::LogLevel::Info : foxglove::LogLevel::Warning,
                std::string("plan: ") + to_string(route.search.status));
        if (route.search.status == SearchStatus::Found) {
          fox.plan_result(route);
          self->send(with_ref({{"type", "plan_result"}, {"result", codec::plan_result_json(route, pr.options.search, mp)}}, ref));
        } else {
          self->send(error_message(ref, to_string(route.search.status),
                                   app::search_status_message(route.search, pr.options.search, mp)));
        }
      } catch (...) {
        done["status"] = "error";
        self->send(current_error_message(ref));
      }
      // The session is free again before the client can read "done" and send its next job.
      net::post(self->ws_.get_executor(), [self, cancel, done] {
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
    auto run = std::make_shared<SimRun>();
    run->candidates = c.simulate.candidates;
    run->ref = c.ref;
    // Advertised now, before the set-up: a Foxglove client can subscribe before the first frame.
    run->channels = std::make_unique<foxglove::HubSink>(ctx_.foxglove, session_id_, foxglove::simulation_topics());
    run->foxglove = std::make_unique<foxglove::RunPublisher>(*run->channels);
    const codec::SimulateRequest sr = c.simulate;
    ctx_.pool.submit_job([self = shared_from_this(), run, sr] {
      try {
        self->send({{"type", "progress"}, {"stage", "planning"}, {"fraction", 0.0}});
        auto map = self->ctx_.store.planning_map(sr.map, PlanningMapParams::for_robot(sr.params.robot));
        std::lock_guard lock(run->m);
        run->map = map;
        run->sim = std::make_unique<Simulation>(*map, sr.scenario, sr.params);
        run->path_version = run->sim->path_version();
        if (run->cancelled) return;  // the client cancelled while it was set up
        run->foxglove->map(*map);
        run->foxglove->simulation_started(sr.params.robot, *run->sim);
        json m = {{"type", "simulation"},
                  {"map", sr.map},
                  {"dt", sr.params.robot.dt},
                  {"robot", codec::to_json(sr.params.robot)},
                  {"path", points_json(run->sim->global_path())},
                  {"obstacles", codec::obstacles_json(run->sim->static_obstacles(), run->sim->moving_obstacles(), run->sim->agents().specs())}};
        if (!run->ref.empty()) m["ref"] = run->ref;
        self->send(m);
        net::post(self->ws_.get_executor(), [self, run] { self->on_sim_ready(run); });
      } catch (...) {
        self->send(current_error_message(run->ref));
        net::post(self->ws_.get_executor(), [self, run] {
          if (self->sim_ == run) self->stop_jobs();
          self->send({{"type", "done"}, {"job", "simulate"}, {"status", "error"}});
        });
      }
    });
    job_ = Job::Simulate;
    sim_ = run;
    sim_ready_ = false;
    paused_ = false;
    pending_steps_ = 0;
    step_in_flight_ = false;
    speed_ = c.speed;
    period_s_ = c.simulate.params.robot.dt;
  }

  void on_sim_ready(const std::shared_ptr<SimRun>& run) {
    if (sim_ != run || closed_) return;
    sim_ready_ = true;
    next_due_ = Clock::now();
    if (paused_ && pending_steps_ > 0) {  // paused and stepped while it was set up
      --pending_steps_;
      return do_step();
    }
    tick();
  }

  Clock::duration period() const {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_ / speed_));
  }

  void tick() {
    if (closed_ || job_ != Job::Simulate || !sim_ready_ || paused_ || step_in_flight_) return;
    if (Clock::now() < next_due_) {
      timer_.expires_at(next_due_);
      timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
        if (!ec) self->tick();
      });
      return;
    }
    do_step();
  }

  void do_step() {
    step_in_flight_ = true;
    auto run = sim_;
    ctx_.pool.submit_task([self = shared_from_this(), run] {
      bool done = false;
      json done_message;
      {
        std::lock_guard lock(run->m);
        if (!run->sim) return;
        const Frame f = run->sim->step();
        if (run->sim->path_version() != run->path_version) {
          run->path_version = run->sim->path_version();
          self->send({{"type", "path"}, {"version", run->path_version}, {"path", points_json(run->sim->global_path())}});
        }
        json fj = codec::to_json(f, run->candidates);
        fj["type"] = "frame";
        if (self->queue_.push_frame(dump(fj))) self->kick();
        if (run->foxglove) run->foxglove->frame(f, *run->sim);
        done = run->sim->done();
        if (done) {
          if (run->foxglove) run->foxglove->simulation_ended(run->sim->metrics());
          run->foxglove.reset();
          run->channels.reset();  // the run's channels end with it
          json d = {{"type", "done"}, {"job", "simulate"}, {"status", to_string(run->sim->metrics().status)},
                    {"metrics", codec::to_json(run->sim->metrics())}};
          if (!run->ref.empty()) d["ref"] = run->ref;
          done_message = std::move(d);
        }
      }
      net::post(self->ws_.get_executor(), [self, run, done, done_message] {
        const bool current = self->sim_ == run;  // not cancelled meanwhile
        self->on_stepped(run, done);
        if (done && current) self->send(done_message);  // after the session is free for the next job
      });
    });
  }

  void on_stepped(const std::shared_ptr<SimRun>& run, bool done) {
    if (sim_ != run) return;
    step_in_flight_ = false;
    if (done) {
      sim_.reset();
      job_ = Job::None;
      return;
    }
    if (paused_) {
      if (pending_steps_ > 0) {
        --pending_steps_;
        do_step();
      }
      return;
    }
    // Frames keep to an absolute schedule; after a long step (a replan) it starts afresh
    // instead of rushing to catch up.
    const Clock::time_point now = Clock::now();
    next_due_ += period();
    if (next_due_ < now - period()) next_due_ = now;
    tick();
  }

  void edit_obstacles(const WsCommand& c) {
    auto run = sim_;
    ctx_.pool.submit_task([self = shared_from_this(), run, c] {
      std::lock_guard lock(run->m);
      if (!run->sim) return;
      try {
        Simulation& sim = *run->sim;
        auto next_id = [&] {
          int id = 0;
          for (const auto& o : sim.static_obstacles()) id = std::max(id, o.id);
          for (const auto& o : sim.moving_obstacles()) id = std::max(id, o.id);
          for (std::size_t i = 0; i < sim.agents().size(); ++i) id = std::max(id, sim.agents().spec(i).id);
          return id + 1;
        };
        if (c.static_obstacle) {
          StaticObstacle o = *c.static_obstacle;
          if (o.id == 0) o.id = next_id();
          sim.add_static_obstacle(o);
        } else if (c.moving_obstacle) {
          MovingObstacle o = *c.moving_obstacle;
          if (o.id == 0) o.id = next_id();
          sim.add_moving_obstacle(o);
        } else if (c.agent) {
          AgentSpec a = *c.agent;
          if (a.id == 0) a.id = next_id();
          sim.add_agent(a);
        } else if (c.type == CommandType::MoveObstacle) {
          sim.move_obstacle(c.id, c.position);
        } else {
          sim.remove_obstacle(c.id);
        }
        json m = {{"type", "obstacles"}, {"obstacles", codec::obstacles_json(sim.static_obstacles(), sim.moving_obstacles(), sim.agents().specs())}};
        if (!c.ref.empty()) m["ref"] = c.ref;
        self->send(m);
      } catch (...) {
        self->send(current_error_message(c.ref));
      }
    });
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
  bool sim_ready_ = false, paused_ = false, step_in_flight_ = false;
  int pending_steps_ = 0;
  double speed_ = 1.0, period_s_ = 0.1;
  Clock::time_point next_due_;
  const std::string session_id_;  // its Foxglove topics: /session/<id>/...
};

}  // namespace

void start_ws_session(tcp::socket socket, beast::http::request<beast::http::empty_body> upgrade,
                      beast::flat_buffer buffer, http::ServerContext& ctx) {
  std::make_shared<WsSession>(std::move(socket), ctx)->run(std::move(upgrade), std::move(buffer));
}

}  // namespace drift::ws
