#include "engine/nav/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/local/diff_drive.hpp"
#include "engine/local/rollout.hpp"
#include "engine/robot/footprint_gap.hpp"

namespace drift {

namespace {

constexpr double kGapCap = 5.0;  // gaps beyond this do not matter to the metrics [m]
// Static obstacles update the clearance field this far around them [m]; nothing the robot
// does depends on clearances beyond it.
constexpr double kFieldReach = 10.0;
constexpr double kFaultWindow = 0.5;   // a contact is the robot's fault if it moved this recently [s]
constexpr double kMovedSpeed = 0.05;   // ... faster than this [m/s]
constexpr double kMovedTurn = 0.1;     // ... or turned faster than this [rad/s]
constexpr double kStandingSpeed = 0.05;  // a robot slower than this is standing [m/s]

double dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

void require(bool ok, const std::string& what) {
  if (!ok) throw EngineError(ErrorCode::InvalidArgument, what);
}

// An obstacle must stand on the map: a circle's centre, a polygon's first vertex, a moving
// obstacle's position.
void require_on_map(const OccupancyGrid& grid, const StaticObstacle& o) {
  const Point2 at = o.is_polygon ? o.polygon.front() : o.centre;
  require(grid.contains_point(at), "obstacle " + std::to_string(o.id) + " is outside the map");
}

void require_on_map(const OccupancyGrid& grid, const MovingObstacle& o) {
  require(grid.contains_point(o.start), "obstacle " + std::to_string(o.id) + " is outside the map");
}

// Where a run's route comes from: improved A* plus smoothing on a planning map.
std::vector<Point2> plan_route(RoutePlanner& planner, const PlanningMap& map, Point2 from, Point2 to,
                               const SimulationParams& p) {
  RouteOptions options;
  options.search = p.search;
  options.smoothing = p.smoothing;
  // A robot stopped close to an obstacle may stand on a cell the footprint does not fit:
  // start from the nearest open cell within a metre.
  const OccupancyGrid& t = map.traversable();
  Cell start = t.cell_at(from);
  if (!t.is_free(start)) {
    const int reach = static_cast<int>(std::ceil(1.0 / t.resolution()));
    double best = 1e18;
    const Cell c = start;
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (t.is_free(n) && dx * dx + dy * dy < best) {
          best = dx * dx + dy * dy;
          start = n;
        }
      }
    }
  }
  const Route r = planner.plan(start, t.contains_point(to) ? t.cell_at(to) : Cell{-1, -1}, options);
  if (r.search.status != SearchStatus::Found) return {};
  std::vector<Point2> path = r.smoothed.points.empty() ? r.path_m : r.smoothed.points;
  path.front() = from;
  return path;
}

}  // namespace

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::Running: return "running";
    case RunStatus::Reached: return "reached";
    case RunStatus::Collided: return "collided";
    case RunStatus::Blocked: return "blocked";
    case RunStatus::Timeout: return "timeout";
  }
  return "running";
}

Simulation::Simulation(const PlanningMap& map, const Scenario& scenario, const SimulationParams& params)
    : Simulation(map, scenario, params, plan_global_route(map, scenario, params)) {}

std::vector<Point2> Simulation::plan_global_route(const PlanningMap& map, const Scenario& scenario,
                                                  const SimulationParams& params) {
  params.validate();
  if (!map.grid().contains_point({scenario.start.x, scenario.start.y}) || !map.grid().contains_point(scenario.goal)) {
    return {};  // the constructor reports it
  }
  RoutePlanner planner(map);
  return plan_route(planner, map, {scenario.start.x, scenario.start.y}, scenario.goal, params);
}

std::vector<Point2> Simulation::plan_global_route(RoutePlanner& planner, const Scenario& scenario,
                                                  const SimulationParams& params) {
  params.validate();
  const PlanningMap& map = planner.map();
  if (!map.grid().contains_point({scenario.start.x, scenario.start.y}) || !map.grid().contains_point(scenario.goal)) {
    return {};
  }
  return plan_route(planner, map, {scenario.start.x, scenario.start.y}, scenario.goal, params);
}

Simulation::Simulation(const PlanningMap& map, const Scenario& scenario, const SimulationParams& params,
                       std::vector<Point2> global_route)
    : map_(&map),
      params_(params),
      dwa_(params.robot, params.dwa),
      safety_(params.robot, params.safety),
      goal_(scenario.goal),
      statics_(scenario.statics),
      world_(map.grid()),
      world_clearance_(map.clearance()),
      world_checker_(world_, world_clearance_, params.robot.footprint) {
  params_.validate();
  require(map.params().footprint == params_.robot.footprint && map.params().margin == params_.robot.margin,
          "the planning map was made for another footprint or margin than the robot's");
  const OccupancyGrid& grid = map.grid();
  const Pose2 s = scenario.start;
  require(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.theta) && std::abs(s.theta) < 1e6,
          "start pose must be finite numbers");
  require(grid.contains_point({s.x, s.y}), "start is outside the map");
  require(grid.contains_point(goal_), "goal is outside the map");
  const std::size_t count = statics_.size() + scenario.moving.size() + scenario.agents.size();
  if (count > static_cast<std::size_t>(params_.max_obstacles)) {
    throw EngineError(ErrorCode::TooLarge, "more than " + std::to_string(params_.max_obstacles) + " obstacles and agents");
  }
  std::vector<int> ids;
  for (const StaticObstacle& o : statics_) {
    validate(o);
    require_on_map(grid, o);
    ids.push_back(o.id);
  }
  for (const MovingObstacle& o : scenario.moving) {
    validate(o);
    require_on_map(grid, o);
    ids.push_back(o.id);
  }
  for (const AgentSpec& a : scenario.agents) ids.push_back(a.id);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    for (std::size_t j = i + 1; j < ids.size(); ++j) {
      require(ids[i] != ids[j], "obstacle and agent ids must be unique, " + std::to_string(ids[i]) + " repeats");
    }
  }
  const double margin = params_.robot.margin;
  require(map.checker().fits(s, margin),
          "start: the robot's footprint does not fit there, keeping its margin of " + std::to_string(margin) + " m");
  require(map.checker().fits_some_heading(goal_, margin),
          "goal: the robot's footprint does not fit there at any heading, keeping its margin of " +
              std::to_string(margin) + " m");
  rebuild_world();
  movers_ = Movers(scenario.moving, scenario.agents, router());
  state_.pose = s;
  last_.pose = s;
  std::vector<Point2> path = std::move(global_route);
  if (path.empty()) {
    status_ = RunStatus::Blocked;
    path = {{s.x, s.y}};
  }
  route_.set(std::move(path));
  last_.status = status_;
  best_remaining_ = route_.length();
  statics_version_ = statics_.empty() ? 0 : 1;
  recovery_.start(world_checker_, params_.robot, state_, route_.path());
}

Simulation::~Simulation() = default;

AgentRouter Simulation::router() const { return AgentRouter(world_, world_clearance_, map_->penalty()); }

void Simulation::check_new_id(int id, int added) const {
  const std::size_t count = statics_.size() + movers_.size() + static_cast<std::size_t>(added);
  if (count > static_cast<std::size_t>(params_.max_obstacles)) {
    throw EngineError(ErrorCode::TooLarge, "more than " + std::to_string(params_.max_obstacles) + " obstacles and agents");
  }
  for (const auto& s : statics_) require(s.id != id, "obstacle id " + std::to_string(id) + " is taken");
  require(!movers_.has(id), "obstacle id " + std::to_string(id) + " is taken");
}

void Simulation::rebuild_world() {
  world_ = map_->grid();
  world_clearance_ = map_->clearance();
  for (const StaticObstacle& o : statics_) world_clearance_.add_blocked_cells(burn_into(world_, o), kFieldReach);
}

Simulation::Blockage Simulation::path_ahead_blocked(const std::vector<PredictedDisc>& movers) const {
  const double margin = params_.robot.margin;
  const Footprint& fp = params_.robot.footprint;
  const std::vector<Point2>& path = route_.path();
  Blockage b;
  const double from = route_.arc(route_.progress());
  for (std::size_t i = route_.progress(); i < path.size() && route_.arc(i) <= from + params_.fusion.blocked_lookahead; ++i) {
    const Pose2 pose{path[i].x, path[i].y, route_.heading(i)};
    b.by_static = b.by_static || !world_checker_.fits(pose, margin);
    for (const PredictedDisc& d : movers) {
      b.by_moving = b.by_moving || gap_to_disc(fp, pose, d.now, d.radius_now, margin) <= 0.0;
    }
    if (b.by_static && b.by_moving) break;
  }
  return b;
}

std::vector<PredictedDisc> Simulation::predict(const std::vector<Sighting>& sensed) const {
  const double dt = params_.robot.dt;
  const double ahead = std::max(params_.dwa.horizon + params_.dwa.wait_check, params_.safety.horizon);
  const int steps = static_cast<int>(std::lround(ahead / dt));
  std::vector<PredictedDisc> out;
  if (!params_.dwa.predict_moving) out = movers_.oracle(sensed, t_, steps, dt, true);  // frozen where seen
  else if (params_.prediction == PredictionSource::Oracle) out = movers_.oracle(sensed, t_, steps, dt, false);
  else out = tracker_.predict(t_, steps, dt, params_.sensing, &world_);
  inflate(out, params_.sensing.room);
  return out;
}

bool Simulation::replan(bool with_movers) {
  ++replans_;
  // Plan around what the robot knows now: the static obstacles, and the movers in range.
  OccupancyGrid known = world_;
  if (with_movers) {
    for (const Sighting& s : movers_.sensed(t_, state_.pose, params_.dwa.sensing_range, world_)) {
      for (const auto& [centre, radius] : covering_discs(s, s.pose)) {
        StaticObstacle disc;
        disc.centre = centre;
        disc.radius = radius + 0.1;
        burn_into(known, disc);
      }
    }
  }
  const PlanningMap planning(std::move(known), map_->params());
  RoutePlanner planner(planning);
  std::vector<Point2> path = plan_route(planner, planning, {state_.pose.x, state_.pose.y}, goal_, params_);
  if (path.empty()) return false;
  route_.set(std::move(path));
  best_remaining_ = route_.length();
  best_remaining_time_ = t_;
  no_admissible_since_ = -1.0;
  recovery_.start(world_checker_, params_.robot, state_, route_.path());
  return true;
}

void Simulation::record_contacts() {
  const RobotParams& rp = params_.robot;
  std::vector<int> now;
  for (const Movers::Gap& g : movers_.gaps(rp.footprint, state_.pose, t_, kGapCap)) {
    min_gap_ = std::min(min_gap_, g.gap);
    last_.min_gap = std::min(last_.min_gap, g.gap);
    if (g.gap > 0.0) continue;
    now.push_back(g.id);
    if (std::find(touching_.begin(), touching_.end(), g.id) != touching_.end()) continue;  // the same contact
    Contact c;
    c.t = t_;
    c.id = g.id;
    c.robot_v = state_.v;
    c.robot_w = state_.w;
    c.mover_speed = g.speed;
    for (const auto& [v, w] : recent_) c.at_fault = c.at_fault || std::abs(v) > kMovedSpeed || std::abs(w) > kMovedTurn;
    contacts_.push_back(c);
    // The robot's fault ends the run; a mover walking into a standing robot does not.
    if (c.at_fault && status_ != RunStatus::Collided) {
      status_ = RunStatus::Collided;
      collided_with_ = "moving";
    }
  }
  touching_ = std::move(now);
}

Frame Simulation::step() {
  if (done()) return last_;
  const FusionParams& f = params_.fusion;
  const RobotParams& rp = params_.robot;
  const Point2 here{state_.pose.x, state_.pose.y};

  // 1. Sense and predict.
  const std::vector<Sighting> seen = movers_.sensed(t_, state_.pose, params_.dwa.sensing_range, world_);
  for (const Sighting& s : seen) tracker_.observe(s);
  const std::vector<PredictedDisc> predicted = predict(seen);

  // 2. Progress along the route, and the carrot ahead of it.
  route_.update(here);
  const std::vector<Point2>& path = route_.path();
  const std::size_t carrot = route_.carrot(f.lookahead, f.blocked_lookahead, [&](std::size_t i) {
    return !world_checker_.fits({path[i].x, path[i].y, route_.heading(i)}, rp.margin);
  });
  const Point2 sub_goal = path[carrot];
  const Blockage blockage = path_ahead_blocked(predicted);
  const bool blocked = blockage.by_static || blockage.by_moving;
  // A static obstacle the route runs into is seen: plan round it now, once for each change
  // of the static obstacles, rather than drive up to it and get stuck.
  if (blockage.by_static && statics_seen_ != statics_version_ && !stopping_ && replans_ < f.max_replans) {
    statics_seen_ = statics_version_;
    replan(false);
  }

  Frame frame;
  frame.step = step_;
  if (dist(here, goal_) <= f.goal_tolerance) {
    status_ = RunStatus::Reached;
    time_to_goal_ = t_;
    state_.v = state_.w = 0.0;
  } else {
    // 3. One DWA cycle, then the safety layer (or a brake, or a manoeuvre first).
    const double reach = rp.v_max * params_.dwa.horizon + params_.dwa.max_deviation + 1.0;
    DwaInput in;
    in.state = state_;
    in.sub_goal = sub_goal;
    in.world = &world_checker_;
    in.path_field = &route_.field(here, reach + 0.5, map_->grid().resolution(), 3.0 * params_.dwa.max_deviation);
    in.movers = predicted;
    in.deviation_scale = blocked ? f.blocked_deviation_scale : 1.0;
    DwaChoice choice = dwa_.choose(in);
    RecoveryCommand recovery;
    SafetyResult safe;
    safe.ttc = params_.safety.horizon;
    auto override_with = [&](double v, double w) {
      choice.v = v;
      choice.w = w;
      choice.best.v = v;
      choice.best.w = w;
      choice.best.points.clear();
    };
    if (stopping_) {
      // Stuck: brake as hard as allowed, whatever the DWA would do.
      recovery_.stop();
      double v = 0.0, w = 0.0;
      brake_along_arc(state_.v, state_.w, rp.a_v * rp.dt, rp.a_w * rp.dt, v, w);
      override_with(v, w);
    } else {
      // The route starts behind the robot: turn on the spot or back up first; then the DWA.
      // Either way the safety layer has the last word.
      if (recovery_.command(world_checker_, rp, state_, route_.path(), recovery)) {
        override_with(recovery.v, recovery.w);
        choice.admissible = true;
      }
      safe = safety_.filter(state_, choice.best.v, choice.best.w, world_checker_, predicted);
      choice.v = safe.v;
      choice.w = safe.w;
    }
    frame.safety = safe.action;
    frame.ttc = safe.ttc;
    frame.chosen = std::move(choice.best);
    frame.candidates = std::move(choice.candidates);
    frame.admissible = choice.admissible;

    // 4. Apply through the tracks on the plant's ground; the movers move on meanwhile.
    const Pose2 before = state_.pose;
    movers_.step(t_, rp.dt, before);
    rp.plant_rates(choice.v, choice.w, state_.v, state_.w);
    state_.pose = advance(state_.pose, state_.v, state_.w, rp.dt);
    t_ += rp.dt;
    ++step_;
    recent_.emplace_back(state_.v, state_.w);
    while (static_cast<double>(recent_.size()) * rp.dt > kFaultWindow + 1e-9) recent_.pop_front();
    distance_ += dist({before.x, before.y}, {state_.pose.x, state_.pose.y});
    w_sum_ += state_.w;
    w_sq_ += state_.w * state_.w;
    if (step_ > 1) w_var_ += std::abs(state_.w - last_w_);
    last_w_ = state_.w;
    const double dev = route_.deviation({state_.pose.x, state_.pose.y});
    dev_sum_ += dev;
    dev_max_ = std::max(dev_max_, dev);

    // 5. Stuck: no admissible velocity for a while, or no progress towards the goal; but
    // standing for movers that block the way is waiting, for up to max_wait.
    if (choice.admissible) {
      no_admissible_since_ = -1.0;
    } else if (no_admissible_since_ < 0.0) {
      no_admissible_since_ = t_;
    }
    const double remaining = route_.remaining({state_.pose.x, state_.pose.y});
    if (remaining < best_remaining_ - f.progress_min) {
      best_remaining_ = remaining;
      best_remaining_time_ = t_;
    }
    const bool for_movers = blockage.by_moving && !blockage.by_static && std::abs(state_.v) < kStandingSpeed;
    if (for_movers && !stopping_) {
      if (waiting_since_ < 0.0) waiting_since_ = t_;
      waited_ += rp.dt;
    } else {
      waiting_since_ = -1.0;
    }
    const bool waiting = waiting_since_ >= 0.0 && t_ - waiting_since_ < f.max_wait;
    if (waiting || (retry_at_ >= 0.0 && t_ < retry_at_)) {
      best_remaining_time_ = t_;
      no_admissible_since_ = -1.0;
    }
    const bool stuck = (no_admissible_since_ >= 0.0 && t_ - no_admissible_since_ >= f.stuck_time) ||
                       t_ - best_remaining_time_ >= f.progress_window;
    if (stuck) stopping_ = true;
    if (stopping_ && std::abs(state_.v) < 1e-9 && std::abs(state_.w) < 1e-9) {
      stopping_ = false;
      waiting_since_ = -1.0;
      if (replans_ >= f.max_replans) {
        status_ = RunStatus::Blocked;
      } else if (!replan(true)) {
        // No way round the movers as they stand: keep the route round the static world
        // and try again after a while; only a static closure ends the run blocked.
        if (replan(false)) retry_at_ = t_ + f.replan_retry;
        else status_ = RunStatus::Blocked;
      }
    }
    if (t_ >= params_.max_time && status_ == RunStatus::Running) status_ = RunStatus::Timeout;
  }

  // Ground truth: the footprint against everything, at the new time, by the clearance rule
  // with no margin (a contact is a gap of 0).
  last_.min_gap = world_checker_.gap(state_.pose, kGapCap);
  if (last_.min_gap <= 0.0 && status_ != RunStatus::Collided) {
    status_ = RunStatus::Collided;
    collided_with_ = map_->checker().fits(state_.pose, 0.0) ? "static" : "map";
  }
  min_gap_ = std::min(min_gap_, last_.min_gap);
  record_contacts();

  frame.t = t_;
  frame.pose = state_.pose;
  frame.v = state_.v;
  frame.w = state_.w;
  const std::vector<Sighting> sensed_now = movers_.sensed(t_, state_.pose, params_.dwa.sensing_range, world_);
  auto seen_now = [&](int id) {
    return std::any_of(sensed_now.begin(), sensed_now.end(), [&](const Sighting& s) { return s.id == id; });
  };
  for (const MovingObstacle& o : movers_.scripted()) frame.moving.push_back({o.id, o.position_at(t_), o.radius, seen_now(o.id)});
  for (std::size_t i = 0; i < movers_.agents().size(); ++i) frame.agents.push_back(movers_.agents().state(i));
  frame.sub_goal_index = static_cast<int>(carrot);
  frame.sub_goal = sub_goal;
  frame.path_blocked = blocked;
  frame.path_version = route_.version();
  frame.min_gap = last_.min_gap;
  frame.status = status_;
  last_ = frame;
  return frame;
}

double Simulation::survivability() const {
  Movers movers = movers_;
  const double dt = params_.robot.dt;
  for (double t = t_; t < params_.max_time; t += dt) {
    for (const Movers::Gap& g : movers.gaps(params_.robot.footprint, state_.pose, t, kGapCap)) {
      if (g.gap <= 0.0) return t - t_;
    }
    movers.step(t, dt, state_.pose);
  }
  return params_.max_time - t_;
}

RunMetrics Simulation::metrics() const {
  RunMetrics m;
  m.status = status_;
  m.collided_with = collided_with_;
  m.time_s = t_;
  m.time_to_goal_s = status_ == RunStatus::Reached ? time_to_goal_ : 0.0;
  m.distance_m = distance_;
  m.min_obstacle_distance_m = std::min(min_gap_, kGapCap);
  m.steps = step_;
  if (step_ > 0) {
    m.mean_deviation_m = dev_sum_ / step_;
    m.max_deviation_m = dev_max_;
    const double mean_w = w_sum_ / step_;
    m.w_std = std::sqrt(std::max(0.0, w_sq_ / step_ - mean_w * mean_w));
    m.w_variation = w_var_;
    m.mean_speed = t_ > 0.0 ? distance_ / t_ : 0.0;
  }
  m.replans = replans_;
  m.contacts = contacts_;
  for (const Contact& c : contacts_) (c.at_fault ? m.collisions_at_fault : m.collisions_not_at_fault) += 1;
  m.waited_s = waited_;
  return m;
}

void Simulation::add_static_obstacle(const StaticObstacle& o) {
  validate(o);
  require_on_map(map_->grid(), o);
  check_new_id(o.id, 1);
  statics_.push_back(o);
  world_clearance_.add_blocked_cells(burn_into(world_, o), kFieldReach);
  ++statics_version_;
  movers_.agents().reroute(router(), t_);
}

void Simulation::add_moving_obstacle(MovingObstacle o) {
  validate(o);
  require_on_map(map_->grid(), o);
  check_new_id(o.id, 1);
  // It starts from where it is given, now.
  o.start_time = std::max(o.start_time, t_);
  movers_.add_scripted(std::move(o));
}

void Simulation::add_agent(AgentSpec a) {
  check_new_id(a.id, 1);
  movers_.agents().add(a, router(), t_);
}

void Simulation::move_obstacle(int id, Point2 position) {
  require(std::isfinite(position.x) && std::isfinite(position.y) && std::abs(position.x) <= 1e6 && std::abs(position.y) <= 1e6,
          "an obstacle's position must be finite");
  for (const MovingObstacle& c : movers_.scripted()) {
    if (c.id != id) continue;
    // Keep its motion, from the new place and time.
    MovingObstacle m = c;
    const Point2 from = m.position_at(t_);
    m.start = position;
    for (Point2& wp : m.waypoints) wp = {wp.x + position.x - from.x, wp.y + position.y - from.y};
    if (m.waypoints.empty()) {
      m.start = {position.x - m.velocity.x * std::max(0.0, t_ - m.start_time),
                 position.y - m.velocity.y * std::max(0.0, t_ - m.start_time)};
    } else {
      m.start_time = t_;
    }
    movers_.remove(id);
    movers_.add_scripted(std::move(m));
    return;
  }
  for (std::size_t i = 0; i < movers_.agents().size(); ++i) {
    if (movers_.agents().spec(i).id == id) {
      movers_.agents().move(id, position, router(), t_);
      return;
    }
  }
  for (auto& s : statics_) {
    if (s.id == id) {
      const Point2 c = s.is_polygon ? s.polygon[0] : s.centre;
      if (s.is_polygon) {
        for (Point2& p : s.polygon) p = {p.x + position.x - c.x, p.y + position.y - c.y};
      } else {
        s.centre = position;
      }
      rebuild_world();
      ++statics_version_;
      movers_.agents().reroute(router(), t_);
      return;
    }
  }
  throw EngineError(ErrorCode::NotFound, "no obstacle with id " + std::to_string(id));
}

void Simulation::remove_obstacle(int id) {
  if (movers_.remove(id)) return;
  const auto s = std::find_if(statics_.begin(), statics_.end(), [&](const StaticObstacle& o) { return o.id == id; });
  if (s != statics_.end()) {
    statics_.erase(s);
    rebuild_world();
    ++statics_version_;
    movers_.agents().reroute(router(), t_);
    return;
  }
  throw EngineError(ErrorCode::NotFound, "no obstacle with id " + std::to_string(id));
}

}  // namespace drift
