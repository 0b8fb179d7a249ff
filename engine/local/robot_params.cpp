#include "engine/local/robot_params.hpp"

#include <cmath>
#include <string>

#include "engine/core/engine_error.hpp"

namespace drift {

void RobotParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, "robot: " + what);
  };
  const double all[] = {radius, v_min, v_max, w_max, a_v, a_w, dt};
  for (double v : all) require(std::isfinite(v), "every parameter must be a finite number");
  require(radius > 0.0 && radius <= 10.0, "radius must be in (0, 10] m");
  require(v_min >= 0.0 && v_min < v_max, "speeds must satisfy 0 <= v_min < v_max");
  require(v_max <= 20.0, "v_max must be at most 20 m/s");
  require(w_max > 0.0 && w_max <= 10.0, "w_max must be in (0, 10] rad/s");
  require(a_v > 0.0 && a_v <= 50.0, "a_v must be in (0, 50] m/s^2");
  require(a_w > 0.0 && a_w <= 50.0, "a_w must be in (0, 50] rad/s^2");
  require(dt > 0.0 && dt <= 1.0, "dt must be in (0, 1] s");
}

}  // namespace drift
