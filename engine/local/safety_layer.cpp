#include "engine/local/safety_layer.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/local/rollout.hpp"
#include "engine/robot/footprint_gap.hpp"

namespace drift {

const char* to_string(SafetyAction a) {
  switch (a) {
    case SafetyAction::None: return "none";
    case SafetyAction::Approach: return "approach";
    case SafetyAction::Slow: return "slow";
    case SafetyAction::Stop: return "stop";
  }
  return "none";
}

void SafetyParams::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, std::string("safety: ") + what);
  };
  require(std::isfinite(horizon) && horizon > 0.0 && horizon <= 30.0, "horizon must be in (0, 30] s");
  require(std::isfinite(stop_margin) && stop_margin >= 0.0 && stop_margin <= horizon,
          "stop_margin must be in [0, horizon] s");
  require(std::isfinite(slow_ttc) && slow_ttc >= 0.0 && slow_ttc <= horizon, "slow_ttc must be in [0, horizon] s");
  require(std::isfinite(approach_distance) && approach_distance >= 0.0 && approach_distance <= 20.0,
          "approach_distance must be in [0, 20] m");
  require(std::isfinite(approach_speed) && approach_speed > 0.0 && approach_speed <= 20.0,
          "approach_speed must be in (0, 20] m/s");
}

SafetyLayer::SafetyLayer(const RobotParams& robot, const SafetyParams& params) : robot_(robot), params_(params) {
  robot_.validate();
  params_.validate();
}

double SafetyLayer::time_to_collision(const RobotState& state, double v, double w, const FootprintChecker& world,
                                      const std::vector<PredictedDisc>& movers) const {
  const int steps = std::max(1, static_cast<int>(std::lround(params_.horizon / robot_.dt)));
  const Footprint& fp = robot_.footprint;
  // A mover whose predicted disc the robot is already in (the room around people and
  // vehicles is bigger than the robot's margin) counts at its present size, and only as the
  // robot comes closer to it: moving away, or standing, is not a collision with it.
  // (closer_than, the rule shared with the DWA.)
  std::vector<double> floor(movers.size());
  for (std::size_t o = 0; o < movers.size(); ++o) floor[o] = closer_than(fp, state.pose, movers[o], 0.0);
  Rollout roll(robot_, state.pose, state.v, state.w, v, w);
  for (int k = 0; k < steps; ++k) {
    const RolloutPoint q = roll.next();
    const Pose2 pose{q.x, q.y, q.theta};
    const double t = (k + 1) * robot_.dt;
    if (!world.fits(pose, 0.0, q.c, q.s)) return t;
    for (std::size_t o = 0; o < movers.size(); ++o) {
      const PredictedDisc& d = movers[o];
      if (d.at.empty()) continue;
      const std::size_t i = std::min(static_cast<std::size_t>(k), d.at.size() - 1);
      const double g = gap_to_disc(fp, pose, q.c, q.s, d.at[i], std::isinf(floor[o]) ? d.radius[i] : d.radius_now, 1e-9);
      if (g <= 0.0 && std::hypot(d.at[i].x - q.x, d.at[i].y - q.y) < floor[o]) return t;
    }
  }
  return params_.horizon;
}

SafetyResult SafetyLayer::filter(const RobotState& state, double v, double w, const FootprintChecker& world,
                                 const std::vector<PredictedDisc>& movers) const {
  const double dv = robot_.a_v * robot_.dt, dw = robot_.a_w * robot_.dt;
  SafetyResult out;
  out.ttc = time_to_collision(state, v, w, world, movers);
  auto pass = [&](double tv, double tw) {
    out.v = ramp_towards(state.v, tv, dv);
    out.w = ramp_towards(state.w, tw, dw);
  };
  pass(v, w);
  if (!params_.enabled) return out;
  // A command that lengthens the time to collision over braking where the robot is (backing
  // away, turning off) is never blocked.
  const double brake_ttc = time_to_collision(state, 0.0, 0.0, world, movers);
  const bool escaping = out.ttc > brake_ttc + 1e-9;
  const double stop_below = std::abs(state.v) / robot_.a_v + params_.stop_margin;
  const bool hit_standing = brake_ttc < params_.horizon;
  if (!escaping && (out.ttc < stop_below || (hit_standing && out.ttc < params_.slow_ttc))) {
    out.action = SafetyAction::Stop;
    brake_along_arc(state.v, state.w, dv, dw, out.v, out.w);
    out.ttc = brake_ttc;
    return out;
  }
  if (!escaping && out.ttc < params_.slow_ttc) {
    out.action = SafetyAction::Slow;
    const double scale = std::clamp((out.ttc - stop_below) / (params_.slow_ttc - stop_below), 0.0, 1.0);
    // v and w scaled alike: the same arc the DWA checked against the walls, driven slower.
    pass(v * scale, w * scale);
    out.ttc = time_to_collision(state, v * scale, w * scale, world, movers);
    return out;
  }
  // Approach: a mover close to the footprint now; the speed is held low unless escaping.
  double nearest = 1e9;
  for (const PredictedDisc& d : movers) {
    nearest = std::min(nearest, gap_to_disc(robot_.footprint, state.pose, d.now, d.radius_now, params_.approach_distance));
  }
  if (!escaping && nearest < params_.approach_distance && std::abs(v) > params_.approach_speed) {
    out.action = SafetyAction::Approach;
    const double scale = params_.approach_speed / std::abs(v);
    pass(v * scale, w * scale);
    out.ttc = time_to_collision(state, v * scale, w * scale, world, movers);
  }
  return out;
}

}  // namespace drift
