#include "server/ws/plan_stream.hpp"

#include "server/app/planner_cache.hpp"
#include "server/codec/ws_messages.hpp"
#include "server/foxglove/foxglove_hub.hpp"
#include "server/foxglove/run_publisher.hpp"

namespace drift::ws {

namespace {

class SearchStream : public SearchObserver {
 public:
  SearchStream(SessionOutput& out, int width, foxglove::RunPublisher& fox) : out_(out), width_(width), fox_(fox) {}
  void on_batch(std::span<const Cell> opened, std::span<const Cell> closed) override {
    out_.send_search(opened, closed, width_);
    fox_.on_batch(opened, closed);
  }

 private:
  SessionOutput& out_;
  int width_;
  foxglove::RunPublisher& fox_;
};

class SmoothingStream : public SmoothingObserver {
 public:
  SmoothingStream(SessionOutput& out, foxglove::RunPublisher& fox) : out_(out), fox_(fox) {}
  void on_raw(std::span<const Point2> raw) override {
    out_.send(codec::smoothing_raw_message(raw));
    fox_.on_raw(raw);
  }
  void on_candidate(std::span<const Point2> curve, int degree, double s, bool within, bool free) override {
    out_.send(codec::smoothing_candidate_message(curve, degree, s, within, free));
    fox_.on_candidate(curve, degree, s, within, free);
  }
  void on_result(std::span<const Point2> path, bool smoothed) override {
    out_.send(codec::smoothing_result_message(path, smoothed));
    fox_.on_result(path, smoothed);
  }

 private:
  SessionOutput& out_;
  foxglove::RunPublisher& fox_;
};

}  // namespace

std::string run_plan(http::ServerContext& ctx, const std::string& session_id, const codec::PlanRequest& pr,
                     const std::string& ref, const CancelToken& cancel, SessionOutput& out) {
  foxglove::HubSink channels(ctx.foxglove, session_id, foxglove::plan_topics());
  foxglove::RunPublisher fox(channels);
  try {
    const PlanningMapParams mp = PlanningMapParams::for_robot(pr.robot);
    out.send(codec::progress_message("loading map", 0.0));
    const auto map = ctx.store.planning_map(pr.map, mp);
    out.send(codec::plan_started_message(pr.map, map->grid()));
    fox.map(*map);
    SearchStream search(out, map->grid().width(), fox);
    SmoothingStream smoothing(out, fox);
    const Route route = app::plan_request(ctx.store, map, pr, {&search, &smoothing}, &cancel);
    const bool found = route.search.status == SearchStatus::Found;
    fox.log(found ? foxglove::LogLevel::Info : foxglove::LogLevel::Warning,
            std::string("plan: ") + to_string(route.search.status));
    if (found) {
      fox.plan_result(route);
      out.send(codec::plan_result_message(ref, codec::plan_result_text(route, pr.options.search, mp)));
    } else {
      out.send(codec::error_message(ref, to_string(route.search.status),
                                    app::search_status_message(route.search, pr.options.search, mp)));
    }
    return codec::plan_done_message(ref, to_string(route.search.status), &route.search.counters);
  } catch (...) {
    out.send(current_error_message(ref));
    return codec::plan_done_message(ref, "error", nullptr);
  }
}

}  // namespace drift::ws
