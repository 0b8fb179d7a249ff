#pragma once
// The tracked chassis as a differential-drive robot (paper 3.1), with defaults for an
// underground handling robot about 1.0 m x 0.6 m moving at walking pace.
namespace drift {

struct RobotParams {
  double radius = 0.6;          // circumscribed circle [m]
  double v_min = 0.0;           // [m/s]; tracks can reverse, but the DWA drives forward
  double v_max = 1.0;           // [m/s]
  double w_max = 1.0;           // [rad/s]
  double a_v = 0.5;             // linear acceleration = deceleration limit [m/s^2]
  double a_w = 1.5;             // angular acceleration limit [rad/s^2]
  double dt = 0.1;              // control period [s]
  void validate() const;        // throws EngineError(InvalidArgument) naming the field
};

}  // namespace drift
