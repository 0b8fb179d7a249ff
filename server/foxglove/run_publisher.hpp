#pragma once
// RunPublisher: what one run does, as messages on its Foxglove topics, handed to a sink
// (the live hub, or an MCAP file). Time stamps are the simulation's time; a plan has no
// clock of its own, so its messages are 1 ms apart in the order they happened.
#include <span>
#include <string>

#include "engine/global/planning_map.hpp"
#include "engine/global/search_observer.hpp"
#include "engine/nav/frame.hpp"
#include "engine/nav/route_planner.hpp"
#include "engine/nav/simulation.hpp"
#include "engine/robot/robot_params.hpp"
#include "engine/smooth/smoothing_observer.hpp"
#include "server/foxglove/topic_messages.hpp"
#include "server/foxglove/topics.hpp"

namespace drift::foxglove {

class TopicSink {
 public:
  virtual ~TopicSink() = default;
  // From any one thread at a time (a run publishes from the thread driving it).
  virtual void publish(Topic topic, TimeNs t, std::string payload) = 0;
  // False when nobody would read the topic: its message is not even encoded.
  virtual bool wants(Topic) const { return true; }
};

class RunPublisher : public SearchObserver, public SmoothingObserver {
 public:
  explicit RunPublisher(TopicSink& sink) : sink_(sink) {}

  void log(LogLevel level, const std::string& text);
  void map(const PlanningMap& map);  // Map and MapWidth

  // A plan: the search and smoothing as they run (the observers), then its routes.
  void on_batch(std::span<const Cell> opened, std::span<const Cell> closed) override;
  void on_raw(std::span<const Point2> raw) override;
  void on_candidate(std::span<const Point2> curve, int degree, double s, bool within_deviation,
                    bool collision_free) override;
  void on_result(std::span<const Point2> path, bool smoothed) override;
  void plan_result(const Route& route);

  // A simulation: the robot, then each frame; the route again whenever it is replanned.
  void simulation_started(const RobotParams& robot, const Simulation& sim);
  void frame(const Frame& f, const Simulation& sim);  // the route and obstacles from sim as they are now
  void simulation_ended(const RunMetrics& metrics);  // the outcome, on the log

 private:
  TimeNs tick();  // plans: the next millisecond
  void send(Topic topic, TimeNs t, const nlohmann::json& message);
  template <class Encode>
  void send_if_wanted(Topic topic, TimeNs t, Encode encode);

  TopicSink& sink_;
  const OccupancyGrid* grid_ = nullptr;
  TimeNs now_ = 0;
  int batch_ = 0, path_version_ = 0;
};

}  // namespace drift::foxglove
