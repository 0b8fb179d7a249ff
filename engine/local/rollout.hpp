#pragma once
// Rollouts for the DWA: from the robot's state, the speeds move towards a target at the
// acceleration limits each period (held to the tracks' limit), and the pose follows the
// kinematics of paper 3.1 (x += v dt cos th, y += v dt sin th, th += w dt).
#include <algorithm>
#include <cmath>

#include "engine/core/geometry.hpp"
#include "engine/robot/robot_params.hpp"

namespace drift {

struct RolloutPoint {
  double x, y, theta;  // pose after the step [m, m, rad]
  double c, s;         // cos and sin of theta
  double v, w;         // the speeds during the step [m/s, rad/s]
};

// The speed one period after `current`, towards `target`, at most `step` away.
inline double ramp_towards(double current, double target, double step) {
  return current + std::clamp(target - current, -step, step);
}

// The speeds one period into braking along the arc being driven: v towards 0 at `dv`, and w
// with it so the curvature holds (the path already checked is the path braked on), within
// `dw`; on the spot, w towards 0.
inline void brake_along_arc(double v, double w, double dv, double dw, double& v_out, double& w_out) {
  v_out = ramp_towards(v, 0.0, dv);
  const double keep = std::abs(v) > 1e-6 ? w * v_out / v : 0.0;
  w_out = ramp_towards(w, keep, dw);
}

// One rollout, a step at a time, so that a caller can stop at the first collision.
class Rollout {
 public:
  Rollout(const RobotParams& robot, Pose2 start, double v0, double w0, double v_target, double w_target);
  // The first call gives the pose after one period and this period's command. Inline: the
  // DWA calls it for every point of every sample.
  RolloutPoint next() {
    if (!steady_) {
      v_ = ramp_towards(v_, v_target_, dv_);
      w_ = ramp_towards(w_, w_target_, dw_);
      const double limit = turn_limit_(v_);
      w_ = std::clamp(w_, -limit, limit);
      steady_ = v_ == v_target_ && w_ == w_target_;
    }
    x_ += v_ * dt_ * c_;
    y_ += v_ * dt_ * s_;
    if (w_ != rot_w_ || first_) {
      rot_w_ = w_;
      cos_sin(w_ * dt_, cr_, sr_);
      first_ = false;
    }
    const double nc = c_ * cr_ - s_ * sr_;
    s_ = s_ * cr_ + c_ * sr_;
    c_ = nc;
    theta_ += w_ * dt_;
    return {x_, y_, theta_, c_, s_, v_, w_};
  }

 private:
  // cos and sin of w dt (series for small angles, see rollout.cpp).
  static void cos_sin(double a, double& c, double& s);
  double dt_, dv_, dw_;
  RobotParams::TurnLimit turn_limit_;
  double x_, y_, theta_, c_, s_, v_, w_, v_target_, w_target_;
  double rot_w_ = 0.0, cr_ = 1.0, sr_ = 0.0;  // the rotation of the last turn rate, reused while it holds
  bool steady_ = false;                       // both speeds at the target: nothing to ramp
  bool first_ = true;
};

// The whole rollout: out[0 .. steps-1].
void rollout(const RobotParams& robot, Pose2 start, double v0, double w0, double v_target, double w_target, int steps,
             RolloutPoint* out);

}  // namespace drift
