#include "engine/agents/agent_router.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/engine_error.hpp"
#include "engine/global/astar.hpp"
#include "engine/global/width_penalty.hpp"

namespace drift {

namespace {

constexpr double kSideGap = 0.25;      // an agent keeping to a side stays this far off the wall [m]
constexpr double kSideSmoothing = 1.0;  // the shift is averaged over this much path either way [m]
constexpr double kPathSmoothing = 0.6;  // people and vehicles round a cell path's staircase over this much either way [m]
constexpr double kWindows[] = {15.0, 40.0, 120.0, 1e9};  // search windows around a leg [m]

// The free distance from p along (dx, dy) to the first non-free cell, up to `limit` [m].
double free_run(const OccupancyGrid& g, Point2 p, double dx, double dy, double limit) {
  const double step = 0.5 * g.resolution();
  double d = 0.0;
  while (d < limit) {
    const Point2 q{p.x + (d + step) * dx, p.y + (d + step) * dy};
    if (!g.is_free_at(q)) break;
    d += step;
  }
  return d;
}

// The clearance a cell needs for an agent of this half width to stand on it: the half width
// from the cell's centre, and half a cell's diagonal for where in the cell it is [m].
double needed_clearance(double half_width, double resolution) {
  return half_width + std::numbers::sqrt2 * 0.5 * resolution;
}

}  // namespace

AgentRouter::AgentRouter(const OccupancyGrid& world, const DistanceField& clearance, const TiledField<std::uint16_t>* penalty)
    : world_(&world), clearance_(&clearance), penalty_(penalty) {}

std::vector<Point2> AgentRouter::leg(Point2 from, Point2 to, double half_width, bool& found) const {
  const OccupancyGrid& g = *world_;
  const double res = g.resolution();
  const float need = static_cast<float>(needed_clearance(half_width, res));
  found = false;
  for (const double margin : kWindows) {
    // The window: the leg's bounding box and the margin, clipped to the map.
    const Cell a = g.cell_towards(from), b = g.cell_towards(to);
    const int m = static_cast<int>(std::min(1e6, margin / res));
    const int x0 = std::max(0, std::min(a.x, b.x) - m), x1 = std::min(g.width() - 1, std::max(a.x, b.x) + m);
    const int y0 = std::max(0, std::min(a.y, b.y) - m), y1 = std::min(g.height() - 1, std::max(a.y, b.y) + m);
    OccupancyGrid window(x1 - x0 + 1, y1 - y0 + 1, res, {g.origin().x + x0 * res, g.origin().y + y0 * res},
                         CellState::Occupied, g.cell_count());
    PenaltySteps pen(window.width(), window.height(), 0);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Cell w{x - x0, y - y0};
        if (g.at({x, y}) == CellState::Free && clearance_->at({x, y}) >= need) window.set(w, CellState::Free);
        if (penalty_) pen.set(w, penalty_->at({x, y}));
      }
    }
    AStar astar(window, penalty_ ? &pen : nullptr);
    SearchParams p = improved_search_params();
    if (!penalty_) p.width_term = WidthTerm::Off, p.lambda = 0.0;
    const SearchResult r = astar.search({a.x - x0, a.y - y0}, {b.x - x0, b.y - y0}, p);
    if (r.status == SearchStatus::StartBlocked || r.status == SearchStatus::GoalBlocked) return {};
    if (r.status != SearchStatus::Found) {
      if (x0 == 0 && y0 == 0 && x1 == g.width() - 1 && y1 == g.height() - 1) return {};
      continue;
    }
    std::vector<Point2> out;
    for (const Cell c : r.path) out.push_back(window.centre_of(c));
    out.front() = from;
    out.back() = to;
    found = true;
    return out;
  }
  return {};
}

std::vector<Point2> AgentRouter::to_side(std::vector<Point2> path, const AgentSpec& agent) const {
  if (agent.side == AgentSide::Centre || path.size() < 3) return path;
  const OccupancyGrid& g = *world_;
  const double hw = half_width(agent);
  const int n = static_cast<int>(path.size());
  const int half = std::max(1, static_cast<int>(kSideSmoothing / g.resolution()));
  // The unit normal towards the agent's side, from the chord over a metre either way (a
  // cell path's staircase would make it jitter), and the room there beyond the agent.
  std::vector<Point2> normal(path.size());
  std::vector<double> room(path.size(), 0.0);
  for (int i = 1; i + 1 < n; ++i) {
    const Point2 a = path[std::max(0, i - half)], b = path[std::min(n - 1, i + half)];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len < 1e-9) continue;
    const double tx = (b.x - a.x) / len, ty = (b.y - a.y) / len;
    normal[i] = agent.side == AgentSide::Right ? Point2{ty, -tx} : Point2{-ty, tx};
    room[i] = std::max(0.0, free_run(g, path[i], normal[i].x, normal[i].y, 10.0) - hw - kSideGap);
  }
  // The shift is the least room over a metre either way (no zig-zag at a crosscut's mouth),
  // and stepped back wherever the shifted point would not keep the agent's half width from
  // the walls; the ends stay where the agent was told to be.
  std::vector<Point2> out(path);
  for (int i = 1; i + 1 < n; ++i) {
    double shift = room[i];
    for (int j = std::max(1, i - half); j <= std::min(n - 2, i + half); ++j) shift = std::min(shift, room[j]);
    for (; shift > 0.0; shift -= 0.5 * g.resolution()) {
      const Point2 q{path[i].x + normal[i].x * shift, path[i].y + normal[i].y * shift};
      if (fits(agent, q)) {
        out[i] = q;
        break;
      }
    }
  }
  return out;
}

bool AgentRouter::fits(const AgentSpec& agent, Point2 p) const {
  const OccupancyGrid& g = *world_;
  const std::optional<Cell> c = g.cell_at(p);
  return c && g.is_free(*c) && clearance_->at(*c) >= needed_clearance(half_width(agent), g.resolution());
}

std::vector<Point2> AgentRouter::route(const AgentSpec& agent, int index) const {
  validate(agent, index);
  const OccupancyGrid& g = *world_;
  const double hw = half_width(agent);
  auto fail = [&](const std::string& what) {
    throw EngineError(ErrorCode::InvalidArgument, "agents[" + std::to_string(index) + "]: " + what);
  };
  for (std::size_t i = 0; i < agent.route.size(); ++i) {
    const Point2 p = agent.route[i];
    if (!g.contains_point(p)) fail("route point " + std::to_string(i) + " is outside the map");
    if (!fits(agent, p)) {
      fail("route point " + std::to_string(i) + " is in rock or an obstacle: a " + to_string(agent.kind) +
           " does not fit there");
    }
  }
  std::vector<Point2> path{agent.route.front()};
  for (std::size_t i = 1; i < agent.route.size(); ++i) {
    bool found = false;
    const std::vector<Point2> l = leg(agent.route[i - 1], agent.route[i], hw, found);
    if (!found) {
      fail("route point " + std::to_string(i) + " cannot be reached from point " + std::to_string(i - 1) +
           " along the roadways");
    }
    path.insert(path.end(), l.begin() + 1, l.end());
  }
  return smoothed(to_side(std::move(path), agent), agent);
}

std::vector<Point2> AgentRouter::smoothed(std::vector<Point2> path, const AgentSpec& agent) const {
  // A moving average over the path (people and vehicles do not walk a cell path's 45-degree
  // staircase), kept only where the agent still fits; the ends stay.
  const int n = static_cast<int>(path.size());
  const int half = std::max(1, static_cast<int>(kPathSmoothing / world_->resolution()));
  if (n < 3) return path;
  std::vector<Point2> out(path);
  for (int i = 1; i + 1 < n; ++i) {
    const int lo = std::max(0, i - half), hi = std::min(n - 1, i + half);
    const int reach = std::min(i - lo, hi - i);  // symmetric, so the ends do not pull it
    Point2 sum{0.0, 0.0};
    for (int j = i - reach; j <= i + reach; ++j) sum.x += path[j].x, sum.y += path[j].y;
    const Point2 q{sum.x / (2 * reach + 1), sum.y / (2 * reach + 1)};
    if (fits(agent, q)) out[i] = q;
  }
  return out;
}

}  // namespace drift
