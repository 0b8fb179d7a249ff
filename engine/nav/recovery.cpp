#include "engine/nav/recovery.hpp"

#include <cmath>
#include <numbers>

#include "engine/local/rollout.hpp"

namespace drift {

namespace {

constexpr double kAligned = 20.0 * std::numbers::pi / 180.0;  // a turn ends this near the route's heading [rad]
constexpr double kMaxReverse = 2.0;                           // the longest back-up [m]
constexpr double kTurnRoundAfter = 2.0;                       // backed along the route this far [m]

}  // namespace

void Recovery::start(const FootprintChecker& world, const RobotParams& robot, const RobotState& state,
                     std::span<const Point2> route) {
  kind_ = start_manoeuvre(world, robot.margin, state.pose, route).manoeuvre;
  reversed_ = 0.0;
}

void Recovery::watch(const FootprintChecker& world, const RobotParams& robot, const RobotState& state,
                     std::span<const Point2> ahead) {
  if (active()) return;
  backwards_ = state.v < -kRestSpeed ? backwards_ - state.v * robot.dt : 0.0;
  if (backwards_ < kTurnRoundAfter) return;
  backwards_ = 0.0;
  const StartManoeuvreReport now = start_manoeuvre(world, robot.margin, state.pose, ahead);
  if (now.manoeuvre != StartManoeuvre::TurnOnSpot || std::abs(now.turn_rad) <= 0.5 * std::numbers::pi) return;
  kind_ = StartManoeuvre::TurnOnSpot;
  reversed_ = 0.0;
}

bool Recovery::command(const FootprintChecker& world, const RobotParams& robot, const RobotState& state,
                       std::span<const Point2> route, RecoveryCommand& out) {
  if (!active()) return false;
  const StartManoeuvreReport now = start_manoeuvre(world, robot.margin, state.pose, route);
  // Room to turn after backing up: turn instead.
  if (kind_ == StartManoeuvre::Reverse && now.manoeuvre == StartManoeuvre::TurnOnSpot) kind_ = StartManoeuvre::TurnOnSpot;
  const bool turning = kind_ == StartManoeuvre::TurnOnSpot;
  if ((turning && std::abs(now.turn_rad) < kAligned) || (!turning && reversed_ >= kMaxReverse)) {
    stop();
    return false;
  }
  const double dv = robot.a_v * robot.dt, dw = robot.a_w * robot.dt;
  out.v = ramp_towards(state.v, turning ? 0.0 : robot.v_min, dv);
  out.w = ramp_towards(state.w, turning ? std::copysign(robot.w_max, now.turn_rad) : 0.0, dw);
  // The margin kept is the robot's, or what it has now if less, as in the DWA.
  const double margin = std::max(0.0, std::min(robot.margin, world.gap(state.pose, robot.margin + 1e-9)) - 1e-6);
  const Pose2 next{state.pose.x + out.v * robot.dt * std::cos(state.pose.theta),
                   state.pose.y + out.v * robot.dt * std::sin(state.pose.theta), state.pose.theta + out.w * robot.dt};
  if (!world.fits(next, margin)) {
    stop();
    return false;
  }
  reversed_ += std::max(0.0, -out.v) * robot.dt;
  return true;
}

}  // namespace drift
