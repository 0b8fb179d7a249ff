#include "engine/agents/agent_set.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

constexpr double kMinerAccel = 1.5;     // a person's speed changes at most this [m/s^2]
constexpr double kVehicleAccel = 1.0;   // [m/s^2]
constexpr double kVehicleBrake = 2.5;   // [m/s^2]
constexpr double kMinerLook = 3.0;      // a yielding miner stops for a robot this near ahead [m]
constexpr double kHeadwayGap = 3.0;     // a yielding vehicle keeps this much room to the robot [m]
constexpr double kHeadwayTime = 2.0;    // and this many seconds of its speed [s]

constexpr double kMinerChord = 0.3;     // a person faces along the path over this much either way [m]
constexpr double kAsideSpeed = 0.6;     // a miner steps aside, and back, at this speed [m/s]
constexpr double kAsideMax = 1.5;       // and at most this far off their path [m]

// The point at arc length s along the path (binary search on the arc lengths).
Point2 point_at(const std::vector<Point2>& path, const std::vector<double>& arc, double s) {
  if (path.size() < 2) return path.front();
  const auto it = std::upper_bound(arc.begin(), arc.end(), s);
  std::size_t i = it == arc.begin() ? 0 : static_cast<std::size_t>(it - arc.begin()) - 1;
  i = std::min(i, path.size() - 2);
  const double seg = arc[i + 1] - arc[i];
  const double u = seg > 0.0 ? std::clamp((s - arc[i]) / seg, 0.0, 1.0) : 0.0;
  const Point2 a = path[i], b = path[i + 1];
  return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)};
}

// The pose at arc length s, facing along the chord from `half` behind to `half` ahead: a
// vehicle's body lies between its axles on the path and turns as it drives round a bend, not
// on the spot at a corner of the path.
Pose2 pose_at(const std::vector<Point2>& path, const std::vector<double>& arc, double s, double half) {
  const Point2 p = point_at(path, arc, s);
  if (path.size() < 2) return {p.x, p.y, 0.0};
  const double end = arc.back();
  const double lo = std::clamp(s - half, 0.0, end), hi = std::clamp(s + half, 0.0, end);
  const Point2 a = point_at(path, arc, lo), b = point_at(path, arc, hi);
  return {p.x, p.y, std::atan2(b.y - a.y, b.x - a.x)};
}

double chord_half(const AgentSpec& a) { return a.kind == AgentKind::Vehicle ? 0.5 * a.length : kMinerChord; }

// The pose `aside` metres to the left of `on` (negative: to the right).
Pose2 stepped(Pose2 on, double aside) {
  return {on.x - std::sin(on.theta) * aside, on.y + std::cos(on.theta) * aside, on.theta};
}

}  // namespace

AgentSet::Walker AgentSet::make(const AgentSpec& spec, std::vector<Point2> path) {
  Walker w;
  w.spec = spec;
  w.path = std::move(path);
  w.arc.assign(w.path.size(), 0.0);
  for (std::size_t i = 1; i < w.path.size(); ++i) {
    w.arc[i] = w.arc[i - 1] + std::hypot(w.path[i].x - w.path[i - 1].x, w.path[i].y - w.path[i - 1].y);
  }
  w.state.id = spec.id;
  w.state.kind = spec.kind;
  w.state.radius = spec.kind == AgentKind::Miner ? spec.radius : 0.0;
  w.state.length = spec.kind == AgentKind::Vehicle ? spec.length : 0.0;
  w.state.width = spec.kind == AgentKind::Vehicle ? spec.width : 0.0;
  place(w, on_path(w, w.s));
  return w;
}

Pose2 AgentSet::on_path(const Walker& w, double s) { return pose_at(w.path, w.arc, s, chord_half(w.spec)); }

void AgentSet::place(Walker& w, Pose2 on) {
  w.state.pose = stepped(on, w.aside);
  w.state.finished = w.s >= w.arc.back() - 1e-9;
}

AgentSet::AgentSet(const std::vector<AgentSpec>& specs, const AgentRouter& router) {
  for (std::size_t i = 0; i < specs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (specs[j].id == specs[i].id) {
        throw EngineError(ErrorCode::InvalidArgument, "agents[" + std::to_string(i) + "]: id " +
                                                          std::to_string(specs[i].id) + " repeats");
      }
    }
    agents_.push_back(make(specs[i], router.route(specs[i], static_cast<int>(i))));
  }
}

void AgentSet::add(const AgentSpec& spec, const AgentRouter& router, double now) {
  AgentSpec s = spec;
  s.start_time = std::max(s.start_time, now);
  agents_.push_back(make(s, router.route(s, static_cast<int>(agents_.size()))));
}

std::vector<AgentSpec> AgentSet::specs() const {
  std::vector<AgentSpec> out;
  for (const Walker& w : agents_) out.push_back(w.spec);
  return out;
}

bool AgentSet::remove(int id) {
  const auto it = std::find_if(agents_.begin(), agents_.end(), [&](const Walker& w) { return w.spec.id == id; });
  if (it == agents_.end()) return false;
  agents_.erase(it);
  return true;
}

void AgentSet::move(int id, Point2 position, const AgentRouter& router, double now) {
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Walker& w = agents_[i];
    if (w.spec.id != id) continue;
    // From the new place on to where it was going.
    AgentSpec s = w.spec;
    s.route = {position, w.path.back()};
    s.start_time = std::max(s.start_time, now);
    w = make(s, router.route(s, static_cast<int>(i)));
    return;
  }
  throw EngineError(ErrorCode::NotFound, "no agent with id " + std::to_string(id));
}

void AgentSet::reroute(const AgentRouter& router, double now) {
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Walker& w = agents_[i];
    if (w.state.finished) continue;
    // From where it is (or would start) on to where it was going.
    AgentSpec s = w.spec;
    s.route = {{w.state.pose.x, w.state.pose.y}, w.path.back()};
    if (w.s > 0.0) s.start_time = now;
    const double speed = w.state.speed;
    w = make(s, router.route(s, static_cast<int>(i)));
    w.state.speed = speed;
  }
}

void AgentSet::step_aside(Walker& w, Pose2 on, bool make_way, bool robot_near, double robot_left, double dt,
                          const AgentRouter& router) {
  if (make_way && w.aside_dir == 0.0) {
    // Away from the robot, or to their own side when it is straight ahead.
    const double own = w.spec.side == AgentSide::Left ? 1.0 : -1.0;
    w.aside_dir = std::abs(robot_left) < 0.1 ? own : (robot_left > 0.0 ? -1.0 : 1.0);
  }
  // Back only once the robot is well clear, not while it goes by beside them.
  if (!make_way && robot_near) return;
  const double goal = make_way ? w.aside_dir * kAsideMax : 0.0;
  const double next = w.aside + std::clamp(goal - w.aside, -kAsideSpeed * dt, kAsideSpeed * dt);
  const Pose2 there = stepped(on, next);
  if (router.fits(w.spec, {there.x, there.y})) {
    w.aside = next;
  } else if (make_way && w.aside == 0.0) {
    w.aside_dir = -w.aside_dir;  // a wall that side: try the other
  }
  if (!make_way && w.aside == 0.0) w.aside_dir = 0.0;
}

void AgentSet::step(double t, double dt, Pose2 robot, const AgentRouter& router) {
  for (Walker& w : agents_) {
    AgentState& st = w.state;
    if (t + dt <= w.spec.start_time || st.finished) {
      st.speed = 0.0;
      continue;
    }
    double target = w.spec.speed;
    bool make_way = false, robot_near = false;
    double robot_left = 0.0;
    if (w.spec.behaviour == AgentBehaviour::Yielding) {
      // The robot relative to the agent: ahead along its heading, and across (to its left).
      const double c = std::cos(st.pose.theta), s = std::sin(st.pose.theta);
      const double dx = robot.x - st.pose.x, dy = robot.y - st.pose.y;
      const double ahead = dx * c + dy * s, left = -dx * s + dy * c, across = std::abs(left);
      if (w.spec.kind == AgentKind::Miner) {
        robot_near = std::hypot(dx, dy) < kMinerLook + w.spec.radius;
        make_way = ahead > 0.0 && robot_near;
        if (make_way) target = 0.0;
        robot_left = left;
      } else if (ahead > 0.0 && across < 0.5 * w.spec.width + 1.5) {
        const double room = ahead - 0.5 * w.spec.length - kHeadwayGap;
        target = std::clamp(room / kHeadwayTime, 0.0, w.spec.speed);
      }
    }
    const double up = (w.spec.kind == AgentKind::Miner ? kMinerAccel : kVehicleAccel) * dt;
    const double down = (w.spec.kind == AgentKind::Miner ? kMinerAccel : kVehicleBrake) * dt;
    st.speed = std::clamp(target, st.speed - down, st.speed + up);
    w.s = std::min(w.arc.back(), w.s + st.speed * dt);
    const Pose2 on = on_path(w, w.s);
    if (w.spec.behaviour == AgentBehaviour::Yielding && w.spec.kind == AgentKind::Miner) {
      step_aside(w, on, make_way, robot_near, robot_left, dt, router);
    }
    place(w, on);
  }
}

AgentState AgentSet::carried_on(std::size_t i, double t, double ahead) const {
  const Walker& w = agents_[i];
  const double moving = std::max(0.0, t + ahead - std::max(t, w.spec.start_time));
  const double speed = t < w.spec.start_time ? w.spec.speed : w.state.speed;
  const double s = std::min(w.arc.back(), w.s + speed * moving);
  AgentState out = w.state;
  out.pose = stepped(on_path(w, s), w.aside);
  out.finished = s >= w.arc.back() - 1e-9;
  out.speed = out.finished ? 0.0 : speed;
  return out;
}

}  // namespace drift
