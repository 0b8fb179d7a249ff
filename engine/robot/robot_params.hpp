#pragma once
// The tracked chassis: its footprint, the clearance it keeps, its track kinematics and its
// limits, with defaults for an underground handling robot about 1.0 m x 0.6 m at walking pace.
//
// Track kinematics follow the ICR model of Martinez et al. 2005 (IJRR 24(10)): with track
// speeds v_l, v_r, gauge B and slip factor chi >= 1 of the ground,
//   v = (v_r + v_l) / 2,   w = (v_r - v_l) / (chi B).
// The controller plans with `slip`; the simulated ground may slip differently (`plant_slip`),
// and then the robot turns by slip / plant_slip of what it was commanded.
#include "engine/robot/footprint.hpp"

namespace drift {

struct RobotParams {
  Footprint footprint;             // default: rectangle 1.0 m x 0.6 m about its centre
  double margin = 0.05;            // clearance the footprint keeps when planning and driving [m]
  double gauge = 0.45;             // B, between the tracks' centre lines [m]
  double track_speed_max = 1.3;    // each track's speed limit, either way [m/s]
  double slip = 1.5;               // chi of the controller's model [-], >= 1
  double plant_slip = 1.5;         // chi of the simulated ground [-], >= 1
  double v_min = -0.3;             // [m/s]; negative: reversing allowed
  double v_max = 1.0;              // [m/s]
  double w_max = 1.0;              // [rad/s]
  double a_v = 0.5;                // linear acceleration = deceleration limit [m/s^2]
  double a_brake = 1.0;            // emergency deceleration, the safety layer's stop [m/s^2], >= a_v
  double a_w = 1.5;                // angular acceleration limit [rad/s^2]
  double dt = 0.1;                 // control period [s]

  void validate() const;           // throws EngineError(InvalidArgument) naming the field

  // The largest |w| [rad/s] the tracks allow at linear speed v [m/s] (model slip), within
  // w_max: |v_r|, |v_l| = |v| + |w| chi B / 2 <= track_speed_max.
  struct TurnLimit {
    double track_speed_max, inv_half_track, w_max;
    double operator()(double v) const {
      const double spare = track_speed_max - (v < 0.0 ? -v : v);
      const double w = spare > 0.0 ? spare * inv_half_track : 0.0;
      return w < w_max ? w : w_max;
    }
  };
  TurnLimit turn_limit() const { return {track_speed_max, 1.0 / (0.5 * slip * gauge), w_max}; }
  double w_limit(double v) const { return turn_limit()(v); }
  // The body rates the chassis really drives when commanded (v, w): the model's track
  // speeds, each held to the track limit, turned into body rates on the plant's ground.
  void plant_rates(double v, double w, double& v_out, double& w_out) const;
};

// Standing, as the fault rule counts it: a robot slower than this, and turning slower than
// this, is not moving (a contact then is the mover's doing).
inline constexpr double kRestSpeed = 0.05;  // [m/s]
inline constexpr double kRestTurn = 0.1;    // [rad/s]
inline bool at_rest(double v, double w) { return (v < 0 ? -v : v) <= kRestSpeed && (w < 0 ? -w : w) <= kRestTurn; }

}  // namespace drift
