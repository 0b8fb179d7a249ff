#pragma once
// AgentSet: the agents of a run, each walking its routed path, stepped one control period at
// a time and deterministically. A non-reactive agent keeps its speed whatever the robot does
// (the worst case); a yielding miner stops while the robot is close ahead of them and steps
// aside, away from it, as far as the roadway allows (then back onto their path once it has
// passed), and a yielding vehicle brakes to keep its headway to the robot.
#include <vector>

#include "engine/agents/agent.hpp"
#include "engine/agents/agent_router.hpp"
#include "engine/core/geometry.hpp"

namespace drift {

class AgentSet {
 public:
  AgentSet() = default;
  // Routes every agent; throws EngineError naming a bad or unroutable one (its index).
  AgentSet(const std::vector<AgentSpec>& specs, const AgentRouter& router);

  // Adds one at `now`: it starts from its first route point. Throws as above.
  void add(const AgentSpec& spec, const AgentRouter& router, double now);
  bool remove(int id);
  // Puts an agent at a new place, keeping its route ahead (re-routed from there).
  void move(int id, Point2 position, const AgentRouter& router, double now);
  // Routes every agent again from where it is (a static obstacle came or went).
  void reroute(const AgentRouter& router, double now);

  // One control period of dt [s] ending at t + dt; `robot` is where the robot is now, and
  // `router` says where a miner stepping aside fits.
  void step(double t, double dt, Pose2 robot, const AgentRouter& router);

  std::size_t size() const { return agents_.size(); }
  const AgentSpec& spec(std::size_t i) const { return agents_[i].spec; }
  std::vector<AgentSpec> specs() const;
  const AgentState& state(std::size_t i) const { return agents_[i].state; }
  const std::vector<Point2>& path(std::size_t i) const { return agents_[i].path; }
  // Where agent i would be `ahead` seconds after t if it carried on as now (at its current
  // speed along its path, or starting at its start time): what an oracle predicts.
  AgentState carried_on(std::size_t i, double t, double ahead) const;

 private:
  struct Walker {
    AgentSpec spec;
    std::vector<Point2> path;
    std::vector<double> arc;  // along path [m]
    double s = 0.0;           // how far along [m]
    double aside = 0.0;       // stepped off the path to its left (negative: right) [m]
    double aside_dir = 0.0;   // the way it steps aside this time (+1 left, -1 right; 0: on its path)
    AgentState state;
  };
  static Walker make(const AgentSpec& spec, std::vector<Point2> path);
  static Pose2 on_path(const Walker& w, double s);  // the pose at s along its path
  static void place(Walker& w, Pose2 on);           // the state's pose: `on` (at s), then aside
  // A yielding miner making way for the robot steps aside from `on`, their pose on the path;
  // afterwards, back onto it.
  static void step_aside(Walker& w, Pose2 on, bool make_way, bool robot_near, double robot_left, double dt,
                         const AgentRouter& router);
  std::vector<Walker> agents_;
};

}  // namespace drift
