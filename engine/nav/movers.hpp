#pragma once
// Movers: everything in a run that moves besides the robot: scripted obstacles (a circle on
// a velocity or waypoints, a function of time) and agents (miners and vehicles walking their
// routed paths). It gives the robot's sensor its sightings, an oracle its true futures, the
// contact test its exact gaps, and the frames their states.
#include <vector>

#include "engine/agents/agent_set.hpp"
#include "engine/local/obstacles.hpp"
#include "engine/local/prediction.hpp"
#include "engine/robot/footprint.hpp"

namespace drift {

class Movers {
 public:
  Movers() = default;
  Movers(std::vector<MovingObstacle> scripted, const std::vector<AgentSpec>& agents, const AgentRouter& router);

  const std::vector<MovingObstacle>& scripted() const { return scripted_; }
  AgentSet& agents() { return agents_; }
  const AgentSet& agents() const { return agents_; }
  std::size_t size() const { return scripted_.size() + agents_.size(); }
  bool has(int id) const;

  void add_scripted(MovingObstacle o) { scripted_.push_back(std::move(o)); }
  bool remove(int id);

  // Agents take one period (yielding ones seeing the robot); scripted ones are functions of time.
  void step(double t, double dt, Pose2 robot, const AgentRouter& router) { agents_.step(t, dt, robot, router); }

  // Every mover as it truly is at t.
  std::vector<Sighting> truth(double t) const;
  // What the robot's sensor sees at t: movers within range of it and in its line of sight.
  std::vector<Sighting> sensed(double t, Pose2 robot, double range, const OccupancyGrid& world) const;
  // An oracle's prediction of the sensed movers: their true futures over `steps` periods
  // (agents carried on as they are now), or, frozen, where they are now.
  std::vector<PredictedDisc> oracle(const std::vector<Sighting>& sensed, double t, int steps, double dt,
                                    bool frozen) const;
  // The smallest gap [m] between the footprint at pose and each mover at t (exact, up to
  // `enough`), with the mover's id and speed.
  struct Gap {
    int id = 0;
    double gap = 0.0;
    double speed = 0.0;
  };
  std::vector<Gap> gaps(const Footprint& footprint, Pose2 pose, double t, double enough) const;

 private:
  std::vector<MovingObstacle> scripted_;
  AgentSet agents_;
};

}  // namespace drift
