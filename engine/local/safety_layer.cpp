#include "engine/local/safety_layer.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/local/diff_drive.hpp"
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
  require(std::isfinite(spread) && spread >= 0.0 && spread <= 5.0, "spread must be in [0, 5]");
  require(std::isfinite(reach) && reach >= 0.0 && reach <= 5.0, "reach must be in [0, 5]");
  require(std::isfinite(resume_after) && resume_after >= 0.0 && resume_after <= 10.0, "resume_after must be in [0, 10] s");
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

namespace {

// The movers as the footprint meets them from where the robot stands. A mover whose
// predicted disc the robot is already in (the room around people and vehicles is bigger than
// the robot's margin) counts at its present size, and only as the robot comes closer to it:
// moving away, or standing, is not a collision with it (closer_than with the robot's margin,
// the rule shared with the DWA, so that the two agree on what the DWA may choose). With a
// spread, each disc grows by that share of the mover's predicted speed every second: a
// vehicle swinging out of a side roadway, or a person turning, leaves a straight track.
class MoverContact {
 public:
  MoverContact(const Footprint& fp, Pose2 here, const std::vector<PredictedDisc>& movers, double margin,
               double spread = 0.0, double reach = 0.0, double dt = 0.0)
      : fp_(fp),
        movers_(movers),
        outer_(fp.circumscribed_radius()),
        floor_(movers.size()),
        growth_(movers.size(), 0.0),
        reach_(movers.size(), 0.0),
        reach_floor_(movers.size()),
        ahead_(movers.size()),
        moving_(movers.size(), false) {
    for (std::size_t o = 0; o < movers.size(); ++o) {
      const PredictedDisc& d = movers[o];
      floor_[o] = closer_than(fp, here, d, margin);
      if (d.at.size() < 2) continue;
      const double step = std::hypot(d.at[1].x - d.at[0].x, d.at[1].y - d.at[0].y);
      growth_[o] = spread * step;  // the spread per period: a share of the distance it moves in one
      moving_[o] = step > 1e-6;
      const double speed = std::hypot(d.velocity.x, d.velocity.y);
      if (speed > 1e-6 && reach > 0.0) {
        reach_[o] = reach * speed * dt;
        ahead_[o] = {d.velocity.x / speed, d.velocity.y / speed};
        reach_floor_[o] = closer_than(fp, here, d.now, d.radius_now + reach_[o], margin);
      }
    }
  }
  // Whether the footprint at `pose` (cos c, sin s) meets a mover `k` periods ahead.
  bool meets(Pose2 pose, double c, double s, int k) const {
    for (std::size_t o = 0; o < movers_.size(); ++o) {
      const PredictedDisc& d = movers_[o];
      if (d.at.empty()) continue;
      const std::size_t i = std::min(static_cast<std::size_t>(k), d.at.size() - 1);
      const double r = (std::isinf(floor_[o]) ? d.radius[i] : d.radius_now) + growth_[o] * (k + 1);
      const double g = gap_to_disc(fp_, pose, c, s, d.at[i], r, 1e-9);
      if (g <= 0.0 && std::hypot(d.at[i].x - pose.x, d.at[i].y - pose.y) < floor_[o]) return true;
      if (reach_[o] > 0.0 && reaches(o, pose, c, s, k)) return true;
    }
    return false;
  }
  // Whether the mover, going any way ahead of it at its speed (a vehicle turning into the
  // roadway the robot is in at a junction, a person turning towards it), reaches the
  // footprint `k` periods ahead: a disc about where it is now, growing at that speed, on the
  // side of it the mover is heading to.
  bool reaches(std::size_t o, Pose2 pose, double c, double s, int k) const {
    const PredictedDisc& d = movers_[o];
    const double behind = (pose.x - d.now.x) * ahead_[o].x + (pose.y - d.now.y) * ahead_[o].y;
    if (behind < -(d.radius_now + outer_)) return false;
    const double g = gap_to_disc(fp_, pose, c, s, d.now, d.radius_now + reach_[o] * (k + 1), 1e-9);
    return g <= 0.0 && std::hypot(d.now.x - pose.x, d.now.y - pose.y) < reach_floor_[o];
  }
  // Whether a robot that moves to `end` gets clear of every moving mover it is already
  // within the room of: turning on the spot, or edging along one, while a person walks that
  // close is how the robot comes to touch them moving. (Beside one standing still, turning
  // is checked as any move is; a robot that may not turn there would wait for good.)
  bool gets_clear(Pose2 end) const {
    for (std::size_t o = 0; o < movers_.size(); ++o) {
      if (std::isinf(floor_[o]) || !moving_[o]) continue;
      const Point2 at = movers_[o].now;
      if (std::hypot(at.x - end.x, at.y - end.y) < floor_[o] + kAway) return false;
    }
    return true;
  }

 private:
  static constexpr double kAway = 0.005;  // further from it than now by this, braked [m]
  const Footprint& fp_;
  const std::vector<PredictedDisc>& movers_;
  double outer_;                // the footprint's circumscribed radius [m]
  std::vector<double> floor_;
  std::vector<double> growth_;  // [m per period]
  std::vector<double> reach_;   // [m per period]
  std::vector<double> reach_floor_;  // closer_than for the reach's first disc
  std::vector<Point2> ahead_;   // the unit direction each mover moves in
  std::vector<bool> moving_;     // predicted to move at all
};

}  // namespace

double SafetyLayer::time_to_collision(const RobotState& state, double v, double w, const FootprintChecker& world,
                                      const std::vector<PredictedDisc>& movers) const {
  const int steps = std::max(1, static_cast<int>(std::lround(params_.horizon / robot_.dt)));
  const MoverContact contact(robot_.footprint, state.pose, movers, robot_.margin);
  Rollout roll(robot_, state.pose, state.v, state.w, v, w);
  for (int k = 0; k < steps; ++k) {
    const RolloutPoint q = roll.next();
    const Pose2 pose{q.x, q.y, q.theta};
    if (!world.fits(pose, 0.0, q.c, q.s) || contact.meets(pose, q.c, q.s, k)) return (k + 1) * robot_.dt;
  }
  return params_.horizon;
}

bool SafetyLayer::passively_safe(const RobotState& state, double v, double w, const FootprintChecker& world,
                                 const std::vector<PredictedDisc>& movers) const {
  const int steps = std::max(1, static_cast<int>(std::lround(params_.horizon / robot_.dt)));
  const MoverContact contact(robot_.footprint, state.pose, movers, robot_.margin, params_.spread, params_.reach, robot_.dt);
  const double dv = robot_.a_brake * robot_.dt, dw = robot_.a_w * robot_.dt;
  Pose2 pose = state.pose;
  const bool moves = !at_rest(v, w);
  double at_rest_from = -1.0;  // the time from which the robot stands [s]
  for (int k = 0; k < steps; ++k) {
    if (k > 0) brake_along_arc(v, w, dv, dw, v, w);
    if (at_rest_from < 0.0 && at_rest(v, w)) at_rest_from = k * robot_.dt;
    if (at_rest_from >= 0.0 && k * robot_.dt >= at_rest_from + params_.stop_margin) return !moves || contact.gets_clear(pose);
    pose = advance(pose, v, w, robot_.dt);
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    if (contact.meets(pose, c, s, k)) return false;
    if (at_rest_from < 0.0 && !world.fits(pose, 0.0, c, s)) return false;
  }
  return at_rest_from >= 0.0 && (!moves || contact.gets_clear(pose));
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
  // A passively safe command that lengthens the time to collision over braking where the
  // robot is (backing away, turning off) is never blocked by the zones.
  const double brake_ttc = time_to_collision(state, 0.0, 0.0, world, movers);
  const bool escaping = out.ttc > brake_ttc + 1e-9;
  out.escaping = escaping;
  const double stop_below = std::abs(state.v) / robot_.a_brake + params_.stop_margin;
  const bool hit_standing = brake_ttc < params_.horizon;
  double brake_v = 0.0, brake_w = 0.0;
  brake_along_arc(state.v, state.w, robot_.a_brake * robot_.dt, dw, brake_v, brake_w);
  auto stop = [&] {
    out.action = SafetyAction::Stop;
    out.v = brake_v;
    out.w = brake_w;
    out.ttc = brake_ttc;
    return out;
  };
  // Passive safety first: a command that braking straight after cannot make safe is not
  // passed, however much later than braking it meets a mover (driving on in front of a
  // vehicle that catches the robot moving is worse than standing).
  if (!passively_safe(state, out.v, out.w, world, movers)) return stop();
  if (!escaping && (out.ttc < stop_below || (hit_standing && out.ttc < params_.slow_ttc))) return stop();
  if (!escaping && out.ttc < params_.slow_ttc) {
    out.action = SafetyAction::Slow;
    const double scale = std::clamp((out.ttc - stop_below) / (params_.slow_ttc - stop_below), 0.0, 1.0);
    // v and w scaled alike: the same arc the DWA checked against the walls, driven slower.
    pass(v * scale, w * scale);
    if (!passively_safe(state, out.v, out.w, world, movers)) return stop();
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
    if (!passively_safe(state, out.v, out.w, world, movers)) return stop();
    out.ttc = time_to_collision(state, v * scale, w * scale, world, movers);
  }
  return out;
}

ResumeHold::ResumeHold(const RobotParams& robot, const SafetyParams& params)
    : needed_(static_cast<int>(std::lround(params.resume_after / robot.dt))) {}

SafetyResult ResumeHold::apply(const RobotState& state, const SafetyResult& result) {
  if (result.action == SafetyAction::Stop) {
    held_ = true;
    clear_ = 0;
    return result;
  }
  if (!held_ || !at_rest(state.v, state.w) || result.escaping || ++clear_ > needed_) {
    held_ = false;
    return result;
  }
  SafetyResult out = result;
  out.action = SafetyAction::Stop;
  out.v = out.w = 0.0;
  return out;
}

}  // namespace drift
