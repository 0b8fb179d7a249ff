#include "engine/nav/movers.hpp"

#include <algorithm>
#include <cmath>

#include "engine/robot/footprint_gap.hpp"

namespace drift {

namespace {

Sighting of_agent(const AgentState& s, double t) {
  Sighting out;
  out.id = s.id;
  out.t = t;
  out.pose = s.pose;
  out.rectangle = s.kind == AgentKind::Vehicle;
  out.radius = s.radius;
  out.length = s.length;
  out.width = s.width;
  return out;
}

// A scripted obstacle's motion at t, from where its script has it a little later: where it
// is, its heading and its speed.
struct ScriptedMotion {
  Pose2 pose;
  double speed = 0.0;  // [m/s]
};
ScriptedMotion scripted_motion(const MovingObstacle& o, double t) {
  constexpr double kAhead = 0.1;  // [s]
  const Point2 a = o.position_at(t), b = o.position_at(t + kAhead);
  const double step = std::hypot(b.x - a.x, b.y - a.y);
  return {{a.x, a.y, step > 1e-9 ? std::atan2(b.y - a.y, b.x - a.x) : 0.0}, step / kAhead};
}

}  // namespace

Movers::Movers(std::vector<MovingObstacle> scripted, const std::vector<AgentSpec>& agents, const AgentRouter& router)
    : scripted_(std::move(scripted)), agents_(agents, router) {}

bool Movers::has(int id) const {
  for (const MovingObstacle& o : scripted_)
    if (o.id == id) return true;
  for (std::size_t i = 0; i < agents_.size(); ++i)
    if (agents_.spec(i).id == id) return true;
  return false;
}

bool Movers::remove(int id) {
  const auto it = std::find_if(scripted_.begin(), scripted_.end(), [&](const MovingObstacle& o) { return o.id == id; });
  if (it != scripted_.end()) {
    scripted_.erase(it);
    return true;
  }
  return agents_.remove(id);
}

std::vector<Sighting> Movers::truth(double t) const {
  std::vector<Sighting> out;
  for (const MovingObstacle& o : scripted_) {
    Sighting s;
    s.id = o.id;
    s.t = t;
    s.pose = scripted_motion(o, t).pose;
    s.radius = o.radius;
    out.push_back(s);
  }
  for (std::size_t i = 0; i < agents_.size(); ++i) out.push_back(of_agent(agents_.state(i), t));
  return out;
}

std::vector<Sighting> Movers::sensed(double t, Pose2 robot, double range, const OccupancyGrid& world) const {
  std::vector<Sighting> out;
  const Point2 eye{robot.x, robot.y};
  const auto in_sight = [&](Point2 q) { return line_of_sight(world, eye, q); };
  for (const Sighting& s : truth(t)) {
    const Point2 middle{s.pose.x, s.pose.y};
    const double reach = range + (s.rectangle ? 0.5 * std::hypot(s.length, s.width) : s.radius);
    if (distance(eye, middle) > reach) continue;
    // Seen when any of it is in sight: its middle, or a point of its outline within range.
    if (in_sight(middle) ||
        std::ranges::any_of(outline_points(s), [&](Point2 q) { return distance(eye, q) <= range && in_sight(q); })) {
      out.push_back(s);
    }
  }
  return out;
}

std::vector<PredictedDisc> Movers::oracle(const std::vector<Sighting>& sensed, double t, int steps, double dt,
                                          bool frozen) const {
  std::vector<PredictedDisc> out;
  for (const Sighting& s : sensed) {
    // The true pose at each step ahead (or now, frozen).
    std::vector<Pose2> poses(static_cast<std::size_t>(steps), s.pose);
    if (!frozen) {
      const auto scripted = std::find_if(scripted_.begin(), scripted_.end(), [&](const MovingObstacle& o) { return o.id == s.id; });
      std::size_t agent = agents_.size();
      for (std::size_t i = 0; i < agents_.size(); ++i)
        if (agents_.spec(i).id == s.id) agent = i;
      for (int k = 0; k < steps; ++k) {
        const double ahead = (k + 1) * dt;
        if (scripted != scripted_.end()) poses[k] = scripted_motion(*scripted, t + ahead).pose;
        else if (agent < agents_.size()) poses[k] = agents_.carried_on(agent, t, ahead).pose;
      }
    }
    const auto now = covering_discs(s, s.pose);
    for (std::size_t d = 0; d < now.size(); ++d) {
      PredictedDisc pd;
      pd.source = s.id;
      pd.now = now[d].first;
      pd.radius_now = now[d].second;
      for (int k = 0; k < steps; ++k) {
        const auto discs = covering_discs(s, poses[k]);
        pd.at.push_back(discs[d].first);
        pd.radius.push_back(discs[d].second);
      }
      if (!frozen) pd.velocity = {(pd.at[0].x - pd.now.x) / dt, (pd.at[0].y - pd.now.y) / dt};
      out.push_back(std::move(pd));
    }
  }
  return out;
}

std::vector<Movers::Gap> Movers::gaps(const Footprint& footprint, Pose2 pose, double t, double enough) const {
  std::vector<Gap> out;
  for (const MovingObstacle& o : scripted_) {
    const ScriptedMotion m = scripted_motion(o, t);
    out.push_back({o.id, gap_to_disc(footprint, pose, {m.pose.x, m.pose.y}, o.radius, enough), m.speed});
  }
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const AgentState& s = agents_.state(i);
    double gap;
    if (s.kind == AgentKind::Miner) {
      gap = gap_to_disc(footprint, pose, {s.pose.x, s.pose.y}, s.radius, enough);
    } else {
      // A vehicle's rectangle against the footprint (a disc footprint against its body).
      const ConvexPolygon body = vehicle_body(s);
      if (footprint.is_circle()) {
        gap = std::max(0.0, distance(body, Point2{pose.x, pose.y}) - footprint.radius());
      } else {
        gap = distance(posed(footprint.body(), pose), body);
      }
      gap = std::min(gap, enough);
    }
    out.push_back({s.id, gap, s.speed});
  }
  return out;
}

}  // namespace drift
