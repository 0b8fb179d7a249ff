#pragma once
// DwaPlanner: one control cycle of the improved DWA (paper 3.2-3.3) for the tracked chassis.
//
// Contract: samples target velocities (v, w) every dv, dw over the speeds reachable within
// target_window (reverse included, within the tracks' limit), plus an explicit brake to a
// standstill; rolls each out over the horizon with the kinematics of paper 3.1, the speeds
// accelerating towards the target at the limits (as Nav2 DWB's StandardTrajectoryGenerator
// does); discards a trajectory where the footprint, facing its heading at each point, breaks
// the one clearance rule against the known world or meets a mover's predicted disc at the
// time of that point (the caller predicts them, or freezes them), or whose end a predicted
// disc reaches within wait_check seconds after the horizon; keeps it only if it can brake before
// the nearest static obstacle along it (Va: |v| <= sqrt(2 d a_v), |w| <= sqrt(2 d a_w)); then
// picks the lowest
//   G = a goal + b vel + c obs + m dev,
// each term min-max normalised over the admissible samples: goal = distance from the
// trajectory's end to the sub-goal, vel = v_max - v, obs = 1 / smallest gap,
// dev = mean distance of the points to the global path / D_max.
// The margin a trajectory keeps is the robot's margin, or the gap it has now if that is less,
// so a robot standing nearer a wall than its margin can always drive away.
// With no admissible sample it brakes as hard as allowed, unless only moving obstacles
// are in the way: then it takes the trajectory that meets them latest.
// The command returned is the first step of the chosen rollout.
#include <vector>

#include "engine/core/geometry.hpp"
#include "engine/local/dwa_params.hpp"
#include "engine/local/local_path_field.hpp"
#include "engine/local/prediction.hpp"
#include "engine/robot/footprint_checker.hpp"
#include "engine/robot/robot_params.hpp"

namespace drift {

struct RobotState {
  Pose2 pose;
  double v = 0.0;  // [m/s]
  double w = 0.0;  // [rad/s]
};

struct Trajectory {
  double v = 0.0, w = 0.0;     // the target velocity it accelerates towards
  std::vector<Point2> points;  // one per dt over the horizon (the first after one step)
  double cost = 0.0;           // total G (0 for rejected ones)
  bool admissible = false;
};

struct DwaInput {
  RobotState state;
  Point2 sub_goal;
  const FootprintChecker* world = nullptr;    // the world as the robot knows it
  const LocalPathField* path_field = nullptr; // null: no deviation term
  // The movers the robot knows of, as discs predicted (or frozen) over the horizon and the
  // wait check: at least (horizon + wait_check) / dt steps each (the last one holds after).
  std::vector<PredictedDisc> movers;
  double deviation_scale = 1.0;               // multiplies m; 0 while the path ahead is blocked
};

struct DwaChoice {
  double v = 0.0, w = 0.0;      // the command for this period
  bool admissible = false;      // false: no sample passed, braking (or evading)
  int samples = 0;              // targets evaluated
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
