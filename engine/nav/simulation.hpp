#pragma once
// Simulation: a deterministic run of the fused planner (paper 3.4) on a map, stepped one
// control period at a time.
//
// Lifecycle: the constructor validates everything, routes the agents and plans the global
// route (improved A* + adaptive smoothing on the map as loaded; the scenario's static
// obstacles are new to it). Each step():
//  1. senses the movers within range and line of sight, and predicts them (from its own
//     sightings; or, for comparison, an oracle's true futures; frozen for the classic DWA);
//  2. moves its progress along the route on, and the carrot it steers for;
//  3. runs one DWA cycle, and passes the command through the predictive safety layer
//     (or brakes when stuck, or turns or backs up first when the route starts behind it);
//  4. applies it through the tracks (the plant may slip otherwise than the controller's
//     model), and moves the agents on (yielding ones seeing the robot);
//  5. checks for contact (exact: the footprint against the map, the static obstacles and
//     every mover; a contact with a mover is the robot's fault if it moved in the last
//     0.5 s, and only then ends the run), for being stuck (it waits while only movers block
//     the way; otherwise it stops, replans around what it has seen, and ends blocked when no
//     route is left), and returns the Frame.
// Obstacles and agents may be added, moved or removed between steps. The same inputs give
// the same frames, bit for bit.
#include <memory>
#include <vector>

#include "engine/global/planning_map.hpp"
#include "engine/local/dwa_planner.hpp"
#include "engine/local/prediction.hpp"
#include "engine/local/safety_layer.hpp"
#include "engine/nav/frame.hpp"
#include "engine/nav/fusion_params.hpp"
#include "engine/nav/obstacle_world.hpp"
#include "engine/nav/progress_watch.hpp"
#include "engine/nav/recovery.hpp"
#include "engine/nav/route_follower.hpp"
#include "engine/nav/route_planner.hpp"
#include "engine/nav/run_recorder.hpp"
#include "engine/nav/scenario.hpp"

namespace drift {

class Simulation {
 public:
  // Throws EngineError(InvalidArgument) for bad parameters, obstacles or agents (an agent's
  // route through rock names the agent), a start or goal outside the map or where the
  // footprint does not fit (the clearance rule with the robot's margin; the goal at some
  // heading), a map planned for another footprint, or more obstacles and agents than
  // params.max_obstacles. The map must outlive the simulation.
  Simulation(const PlanningMap& map, const Scenario& scenario, const SimulationParams& params);
  Simulation(const PlanningMap&&, const Scenario&, const SimulationParams&) = delete;
  // The same with the global route given [m] (from scenario.start to scenario.goal), for
  // comparing controllers on one route; an empty route means none was found.
  Simulation(const PlanningMap& map, const Scenario& scenario, const SimulationParams& params,
             std::vector<Point2> global_route);
  ~Simulation();

  // The route a run plans at its start: improved A* plus smoothing on the map as loaded.
  static std::vector<Point2> plan_global_route(const PlanningMap& map, const Scenario& scenario,
                                               const SimulationParams& params);
  // The same with a planner made once for many routes on its map.
  static std::vector<Point2> plan_global_route(RoutePlanner& planner, const Scenario& scenario,
                                               const SimulationParams& params);

  bool done() const { return status_ != RunStatus::Running; }
  Frame step();  // after done() it returns the last frame again
  RunMetrics metrics() const;
  // The scenario's survivability [s]: how long a robot standing still where it is now would
  // last before a mover touches it (the movers go on from now; max_time when none does).
  double survivability() const;

  // The global route in use [m], and how often it was replaced.
  const std::vector<Point2>& global_path() const { return route_.path(); }
  int path_version() const { return route_.version(); }
  const std::vector<StaticObstacle>& static_obstacles() const { return world_.statics(); }
  const std::vector<MovingObstacle>& moving_obstacles() const { return world_.movers().scripted(); }
  const AgentSet& agents() const { return world_.movers().agents(); }
  double time() const { return t_; }

  // Between steps. Ids must be unique; these throw EngineError for bad input or limits.
  void add_static_obstacle(const StaticObstacle& o);
  void add_moving_obstacle(MovingObstacle o);  // o.start is where it is now; it moves from now
  void add_agent(AgentSpec a);                 // it starts from its first route point now
  void move_obstacle(int id, Point2 position);
  void remove_obstacle(int id);

 private:
  struct Blockage {
    bool by_static = false, by_moving = false;
  };
  bool replan(bool with_movers);
  Blockage path_ahead_blocked(const std::vector<PredictedDisc>& movers) const;
  std::vector<PredictedDisc> predict(const std::vector<Sighting>& sensed) const;
  // The parts of a step, in order.
  void command(Frame& frame, Point2 sub_goal, bool blocked, const std::vector<PredictedDisc>& predicted);
  void drive(double v, double w);
  void watch_progress(const Blockage& blockage, bool admissible);
  void check_contact();
  void describe(Frame& frame, std::size_t carrot, Point2 sub_goal, bool blocked) const;

  const PlanningMap* map_;
  SimulationParams params_;
  DwaPlanner dwa_;
  SafetyLayer safety_;
  ResumeHold resume_;            // the safety layer's memory: standing after a stop
  Point2 goal_;
  ObstacleWorld world_;          // the map with the static obstacles, and the movers
  MoverTracker tracker_;
  RouteFollower route_;
  Recovery recovery_;            // a turn on the spot or a back-up before the DWA drives
  RobotState state_;
  double t_ = 0.0;
  int step_ = 0;
  RunStatus status_ = RunStatus::Running;
  std::string collided_with_;
  Frame last_;
  ProgressWatch progress_;       // stuck detection
  int replans_ = 0;
  int statics_seen_ = 0;  // the statics' version last planned round when it blocked the route
  RunRecorder recorder_;         // the metrics and contacts
  double time_to_goal_ = 0.0;
};

}  // namespace drift
