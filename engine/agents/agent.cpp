#include "engine/agents/agent.hpp"

#include <cmath>

#include "engine/core/engine_error.hpp"

namespace drift {

const char* to_string(AgentKind k) { return k == AgentKind::Miner ? "miner" : "vehicle"; }
const char* to_string(AgentBehaviour b) { return b == AgentBehaviour::NonReactive ? "non_reactive" : "yielding"; }
const char* to_string(AgentSide s) {
  switch (s) {
    case AgentSide::Right: return "right";
    case AgentSide::Left: return "left";
    case AgentSide::Centre: return "centre";
  }
  return "right";
}

void validate(const AgentSpec& a, int index) {
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, "agents[" + std::to_string(index) + "]: " + what);
  };
  require(a.route.size() >= 2 && a.route.size() <= 64, "a route needs 2 to 64 points: the start and its waypoints");
  for (const Point2& p : a.route) {
    require(std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) <= 1e6 && std::abs(p.y) <= 1e6,
            "route points must be finite numbers within 1e6 m");
  }
  const double top = a.kind == AgentKind::Miner ? 3.0 : 10.0;
  require(std::isfinite(a.speed) && a.speed > 0.0 && a.speed <= top,
          std::string("speed must be above 0 and at most ") + (a.kind == AgentKind::Miner ? "3" : "10") + " m/s");
  require(std::isfinite(a.start_time) && a.start_time >= 0.0 && a.start_time <= 1e6, "start_time must be >= 0 s");
  if (a.kind == AgentKind::Miner) {
    require(std::isfinite(a.radius) && a.radius >= 0.1 && a.radius <= 1.0, "a miner's radius must be in [0.1, 1] m");
  } else {
    require(std::isfinite(a.length) && a.length >= 0.5 && a.length <= 20.0, "a vehicle's length must be in [0.5, 20] m");
    require(std::isfinite(a.width) && a.width >= 0.5 && a.width <= 6.0, "a vehicle's width must be in [0.5, 6] m");
  }
}

double half_width(const AgentSpec& a) { return a.kind == AgentKind::Miner ? a.radius : 0.5 * a.width; }

ConvexPolygon vehicle_body(const AgentState& s) {
  ConvexPolygon body;
  body.n = 4;
  const double l = 0.5 * s.length, w = 0.5 * s.width;
  body.v[0] = {-l, -w};
  body.v[1] = {l, -w};
  body.v[2] = {l, w};
  body.v[3] = {-l, w};
  return posed(body, s.pose);
}

}  // namespace drift
