#pragma once
// DwaPlanner: one control cycle of the improved DWA (paper 3.2-3.3).
//
// Contract: samples (v, w) over the dynamic window Vs ∩ Vd every dv, dw; rolls each out at
// constant (v, w) over the horizon with the kinematics of paper 3.1; discards a trajectory
// whose circle (robot radius + safety margin) touches the static map or, at the time of
// each point, a sensed moving obstacle (predicted forward, or frozen), or whose end a
// predicted obstacle reaches within wait_check seconds after the horizon (so the robot can
// always stop and let it pass); keeps it only if it
// can brake before the nearest static obstacle (Va: v <= sqrt(2 d a_v), |w| <= sqrt(2 d a_w),
// d the smallest gap to the map along it); then picks the lowest
//   G = a goal + b vel + c obs + m dev,
// each term min-max normalised over the admissible samples: goal = distance from the
// trajectory's end to the sub-goal, vel = v_max - v, obs = 1 / smallest gap,
// dev = mean distance of the points to the global path / D_max.
// With no admissible sample it brakes as hard as allowed, unless only moving obstacles
// are in the way: then it takes the trajectory that meets them latest (standing still would
// only wait for them).
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/grid/distance_field.hpp"
#include "engine/grid/occupancy_grid.hpp"
#include "engine/local/dwa_params.hpp"
#include "engine/local/local_path_field.hpp"
#include "engine/local/obstacles.hpp"
#include "engine/local/robot_params.hpp"

namespace drift {

struct RobotState {
  Pose2 pose;
  double v = 0.0;  // [m/s]
  double w = 0.0;  // [rad/s]
};

struct Trajectory {
  double v = 0.0, w = 0.0;
  std::vector<Point2> points;  // one per dt over the horizon (the first after one step)
  double cost = 0.0;           // total G (0 for rejected ones)
  bool admissible = false;
};

struct DwaInput {
  RobotState state;
  Point2 sub_goal;
  const OccupancyGrid* grid = nullptr;        // the world as the robot knows it
  const DistanceField* clearance = nullptr;
  const LocalPathField* path_field = nullptr; // null: no deviation term
  std::vector<const MovingObstacle*> sensed;  // moving obstacles within range
  double time = 0.0;                          // now [s], for obstacle prediction
  double deviation_scale = 1.0;               // multiplies m; 0 while the path ahead is blocked
};

struct DwaChoice {
  double v = 0.0, w = 0.0;
  bool admissible = false;      // false: no sample passed, braking
  int samples = 0;              // (v, w) pairs evaluated
  int admissible_count = 0;
  Trajectory best;
  std::vector<Trajectory> candidates;  // an even sample of the evaluated ones, bounded
};

class DwaPlanner {
 public:
  DwaPlanner(const RobotParams& robot, const DwaParams& params);  // validates both
  DwaChoice choose(const DwaInput& in) const;
  const RobotParams& robot() const { return robot_; }
  const DwaParams& params() const { return params_; }

 private:
  RobotParams robot_;
  DwaParams params_;
};

}  // namespace drift
