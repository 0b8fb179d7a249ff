#pragma once
// Parameters of the (improved) Dynamic Window Approach, paper 3.2-3.3, with defaults.
#include "engine/robot/robot_params.hpp"

namespace drift {

struct DwaParams {
  double v_resolution = 0.025;     // dv, sampling step of the target linear speed [m/s]
  double w_resolution = 0.05;      // dw, sampling step of the target angular speed [rad/s]
  double horizon = 3.0;            // prediction horizon [s], a multiple of dt
  double target_window = 0.6;      // targets are the speeds the robot reaches within this [s];
                                   // each rollout accelerates towards its target at the limits
  double goal_weight = 1.0;        // a: distance from the trajectory's end to the sub-goal
  double velocity_weight = 0.3;    // b: v_max - v
  double obstacle_weight = 0.3;    // c: 1 / smallest gap to an obstacle
  double deviation_weight = 0.8;   // m: mean distance to the global path / D_max; 0 = classic
  double max_deviation = 1.0;      // D_max [m]
  double sensing_range = 10.0;     // movers farther than this are not seen [m]
  bool predict_moving = true;      // false: moving obstacles are frozen where they are seen
  double wait_check = 3.0;         // the trajectory's end must stay clear of predicted moving
                                   // obstacles this much longer, so stopping there is safe [s]
  int max_candidates_reported = 24;  // candidate trajectories kept in a frame

  void validate(const RobotParams& robot) const;  // throws EngineError(InvalidArgument)
  static DwaParams classic();   // m = 0 and frozen obstacles, as the paper's baseline
};

}  // namespace drift
