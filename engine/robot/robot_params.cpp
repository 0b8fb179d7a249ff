#include "engine/robot/robot_params.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/engine_error.hpp"

namespace drift {

void RobotParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, "robot: " + what);
  };
  const double all[] = {margin, gauge, track_speed_max, slip, plant_slip, v_min, v_max, w_max, a_v, a_brake, a_w, dt};
  for (double v : all) require(std::isfinite(v), "every parameter must be a finite number");
  require(margin >= 0.0 && margin <= 2.0, "margin must be in [0, 2] m");
  require(gauge > 0.0 && gauge <= 10.0, "gauge must be in (0, 10] m");
  require(track_speed_max > 0.0 && track_speed_max <= 30.0, "track_speed_max must be in (0, 30] m/s");
  require(slip >= 1.0 && slip <= 10.0, "slip must be in [1, 10]");
  require(plant_slip >= 1.0 && plant_slip <= 10.0, "plant_slip must be in [1, 10]");
  require(v_min < v_max, "v_min must be less than v_max");
  require(v_min >= -20.0 && v_min <= 0.0, "v_min must be in [-20, 0] m/s");
  require(v_max > 0.0 && v_max <= 20.0, "v_max must be in (0, 20] m/s");
  require(v_max <= track_speed_max && -v_min <= track_speed_max, "the speed limits must be within track_speed_max");
  require(w_max > 0.0 && w_max <= 10.0, "w_max must be in (0, 10] rad/s");
  require(a_v > 0.0 && a_v <= 50.0, "a_v must be in (0, 50] m/s^2");
  require(a_brake >= a_v && a_brake <= 50.0, "a_brake must be in [a_v, 50] m/s^2");
  require(a_w > 0.0 && a_w <= 50.0, "a_w must be in (0, 50] rad/s^2");
  require(dt > 0.0 && dt <= 1.0, "dt must be in (0, 1] s");
}

void RobotParams::plant_rates(double v, double w, double& v_out, double& w_out) const {
  const double half = 0.5 * slip * gauge * w;
  const double right = std::clamp(v + half, -track_speed_max, track_speed_max);
  const double left = std::clamp(v - half, -track_speed_max, track_speed_max);
  v_out = 0.5 * (right + left);
  w_out = (right - left) / (plant_slip * gauge);
}

}  // namespace drift
