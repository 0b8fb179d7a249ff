#include "engine/nav/fusion_params.hpp"

#include <cmath>
#include <string>

#include "engine/core/engine_error.hpp"

namespace drift {

void FusionParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, "fusion: " + what);
  };
  const double all[] = {lookahead,  goal_tolerance, blocked_lookahead, blocked_deviation_scale, stuck_time,
                        progress_window, progress_min, max_wait, replan_retry};
  for (double v : all) require(std::isfinite(v), "every parameter must be a finite number");
  require(lookahead > 0.1 && lookahead <= 100.0, "lookahead must be in (0.1, 100] m");
  require(max_wait >= 0.0 && max_wait <= 3600.0, "max_wait must be in [0, 3600] s");
  require(replan_retry > 0.0 && replan_retry <= 600.0, "replan_retry must be in (0, 600] s");
  require(goal_tolerance > 0.0 && goal_tolerance <= 10.0, "goal_tolerance must be in (0, 10] m");
  require(blocked_lookahead >= 0.0 && blocked_lookahead <= 100.0, "blocked_lookahead must be in [0, 100] m");
  require(blocked_deviation_scale >= 0.0 && blocked_deviation_scale <= 1.0, "blocked_deviation_scale must be in [0, 1]");
  require(stuck_time > 0.0 && progress_window > 0.0 && progress_min >= 0.0, "stuck limits must be positive");
  require(max_replans >= 0 && max_replans <= 100, "max_replans must be in 0..100");
}

void SimulationParams::validate() const {
  dwa.validate(robot);
  sensing.validate();
  safety.validate();
  fusion.validate();
  search.validate();
  smoothing.validate();
  if (!std::isfinite(max_time) || max_time <= 0.0 || max_time > 86400.0) {
    throw EngineError(ErrorCode::InvalidArgument, "max_time must be in (0, 86400] s");
  }
  if (max_obstacles < 0 || max_obstacles > 10000) {
    throw EngineError(ErrorCode::InvalidArgument, "max_obstacles must be in 0..10000");
  }
}

}  // namespace drift
