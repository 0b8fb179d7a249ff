#include "engine/nav/obstacle_world.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

// Static obstacles update the clearance field this far around them [m]; nothing the robot
// does depends on clearances beyond it.
constexpr double kFieldReach = 10.0;

// An obstacle must stand on the map: a circle's centre, a polygon's first vertex, a moving
// obstacle's position.
void require_on_map(const OccupancyGrid& grid, const StaticObstacle& o) {
  const Point2 at = o.is_polygon ? o.polygon.front() : o.centre;
  require_argument(grid.contains_point(at), "obstacle " + std::to_string(o.id) + " is outside the map");
}

void require_on_map(const OccupancyGrid& grid, const MovingObstacle& o) {
  require_argument(grid.contains_point(o.start), "obstacle " + std::to_string(o.id) + " is outside the map");
}

void require_room(std::size_t count, int max_count) {
  if (count > static_cast<std::size_t>(max_count)) {
    throw EngineError(ErrorCode::TooLarge, "more than " + std::to_string(max_count) + " obstacles and agents");
  }
}

}  // namespace

ObstacleWorld::ObstacleWorld(const PlanningMap& map, const Footprint& footprint)
    : map_(&map), grid_(map.grid()), clearance_(map.clearance()), checker_(grid_, clearance_, footprint) {}

void ObstacleWorld::populate(const Scenario& scenario, int max_count) {
  max_count_ = max_count;
  require_room(scenario.statics.size() + scenario.moving.size() + scenario.agents.size(), max_count);
  std::vector<int> ids;
  for (const StaticObstacle& o : scenario.statics) {
    validate(o);
    require_on_map(map_->grid(), o);
    ids.push_back(o.id);
  }
  for (const MovingObstacle& o : scenario.moving) {
    validate(o);
    require_on_map(map_->grid(), o);
    ids.push_back(o.id);
  }
  for (const AgentSpec& a : scenario.agents) ids.push_back(a.id);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    for (std::size_t j = i + 1; j < ids.size(); ++j) {
      require_argument(ids[i] != ids[j], "obstacle and agent ids must be unique, " + std::to_string(ids[i]) + " repeats");
    }
  }
  statics_ = scenario.statics;
  rebuild();
  movers_ = Movers(scenario.moving, scenario.agents, router());
  statics_version_ = statics_.empty() ? 0 : 1;
}

AgentRouter ObstacleWorld::router() const { return AgentRouter(grid_, clearance_, &map_->penalty()); }

void ObstacleWorld::check_new_id(int id) const {
  require_room(statics_.size() + movers_.size() + 1, max_count_);
  for (const auto& s : statics_) require_argument(s.id != id, "obstacle id " + std::to_string(id) + " is taken");
  require_argument(!movers_.has(id), "obstacle id " + std::to_string(id) + " is taken");
}

void ObstacleWorld::rebuild() {
  grid_ = map_->grid();
  clearance_ = map_->clearance();
  for (const StaticObstacle& o : statics_) clearance_.add_blocked_cells(burn_into(grid_, o), kFieldReach);
}

void ObstacleWorld::statics_changed(double t) {
  ++statics_version_;
  movers_.agents().reroute(router(), t);
}

void ObstacleWorld::add_static(const StaticObstacle& o, double t) {
  validate(o);
  require_on_map(map_->grid(), o);
  check_new_id(o.id);
  statics_.push_back(o);
  clearance_.add_blocked_cells(burn_into(grid_, o), kFieldReach);
  statics_changed(t);
}

void ObstacleWorld::add_moving(MovingObstacle o, double t) {
  validate(o);
  require_on_map(map_->grid(), o);
  check_new_id(o.id);
  o.start_time = std::max(o.start_time, t);
  movers_.add_scripted(std::move(o));
}

void ObstacleWorld::add_agent(const AgentSpec& a, double t) {
  check_new_id(a.id);
  movers_.agents().add(a, router(), t);
}

void ObstacleWorld::move(int id, Point2 position, double t) {
  require_argument(std::isfinite(position.x) && std::isfinite(position.y) && std::abs(position.x) <= 1e6 && std::abs(position.y) <= 1e6,
          "an obstacle's position must be finite");
  for (const MovingObstacle& c : movers_.scripted()) {
    if (c.id != id) continue;
    // Keep its motion, from the new place and time.
    MovingObstacle m = c;
    const Point2 from = m.position_at(t);
    m.start = position;
    for (Point2& wp : m.waypoints) wp = {wp.x + position.x - from.x, wp.y + position.y - from.y};
    if (m.waypoints.empty()) {
      m.start = {position.x - m.velocity.x * std::max(0.0, t - m.start_time),
                 position.y - m.velocity.y * std::max(0.0, t - m.start_time)};
    } else {
      m.start_time = t;
    }
    movers_.remove(id);
    movers_.add_scripted(std::move(m));
    return;
  }
  for (std::size_t i = 0; i < movers_.agents().size(); ++i) {
    if (movers_.agents().spec(i).id == id) {
      movers_.agents().move(id, position, router(), t);
      return;
    }
  }
  for (auto& s : statics_) {
    if (s.id != id) continue;
    const Point2 c = s.is_polygon ? s.polygon[0] : s.centre;
    if (s.is_polygon) {
      for (Point2& p : s.polygon) p = {p.x + position.x - c.x, p.y + position.y - c.y};
    } else {
      s.centre = position;
    }
    rebuild();
    statics_changed(t);
    return;
  }
  throw EngineError(ErrorCode::NotFound, "no obstacle with id " + std::to_string(id));
}

void ObstacleWorld::remove(int id, double t) {
  if (movers_.remove(id)) return;
  const auto s = std::find_if(statics_.begin(), statics_.end(), [&](const StaticObstacle& o) { return o.id == id; });
  if (s == statics_.end()) throw EngineError(ErrorCode::NotFound, "no obstacle with id " + std::to_string(id));
  statics_.erase(s);
  rebuild();
  statics_changed(t);
}

}  // namespace drift
