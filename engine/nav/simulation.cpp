#include "engine/nav/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/engine_error.hpp"
#include "engine/local/diff_drive.hpp"
#include "engine/local/rollout.hpp"
#include "engine/nav/run_route.hpp"
#include "engine/robot/footprint_gap.hpp"

namespace drift {

namespace {

constexpr double kGapCap = RunRecorder::kGapCap;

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
  RoutePlanner planner(map);
  return plan_global_route(planner, scenario, params);
}

std::vector<Point2> Simulation::plan_global_route(RoutePlanner& planner, const Scenario& scenario,
                                                  const SimulationParams& params) {
  params.validate();
  const PlanningMap& map = planner.map();
  if (!map.grid().contains_point({scenario.start.x, scenario.start.y}) || !map.grid().contains_point(scenario.goal)) {
    return {};  // the constructor reports it
  }
  return plan_run_route(planner, {scenario.start.x, scenario.start.y}, scenario.goal, params);
}

Simulation::Simulation(const PlanningMap& map, const Scenario& scenario, const SimulationParams& params,
                       std::vector<Point2> global_route)
    : map_(&map),
      params_(params),
      dwa_(params.robot, params.dwa),
      safety_(params.robot, params.safety),
      resume_(params.robot, params.safety),
      goal_(scenario.goal),
      world_(map, params.robot.footprint) {
  params_.validate();
  require_argument(map.params().footprint == params_.robot.footprint && map.params().margin == params_.robot.margin,
          "the planning map was made for another footprint or margin than the robot's");
  const OccupancyGrid& grid = map.grid();
  const Pose2 s = scenario.start;
  require_argument(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.theta) && std::abs(s.theta) < 1e6,
          "start pose must be finite numbers");
  require_argument(grid.contains_point({s.x, s.y}), "start is outside the map");
  require_argument(grid.contains_point(goal_), "goal is outside the map");
  world_.populate(scenario, params_.max_obstacles);
  const double margin = params_.robot.margin;
  require_argument(map.checker().fits(s, margin),
          "start: the robot's footprint does not fit there, keeping its margin of " + std::to_string(margin) + " m");
  require_argument(map.checker().fits_some_heading(goal_, margin),
          "goal: the robot's footprint does not fit there at any heading, keeping its margin of " +
              std::to_string(margin) + " m");
  state_.pose = s;
  last_.pose = s;
  std::vector<Point2> path = std::move(global_route);
  if (path.empty()) {
    status_ = RunStatus::Blocked;
    path = {{s.x, s.y}};
  }
  route_.set(std::move(path));
  last_.status = status_;
  progress_.restart(route_.length(), t_);
  recovery_.start(world_.checker(), params_.robot, state_, route_.path());
}

Simulation::~Simulation() = default;

Simulation::Blockage Simulation::path_ahead_blocked(const std::vector<PredictedDisc>& movers) const {
  const double margin = params_.robot.margin;
  const Footprint& fp = params_.robot.footprint;
  const std::vector<Point2>& path = route_.path();
  Blockage b;
  const double from = route_.arc(route_.progress());
  for (std::size_t i = route_.progress(); i < path.size() && route_.arc(i) <= from + params_.fusion.blocked_lookahead; ++i) {
    const Pose2 pose{path[i].x, path[i].y, route_.heading(i)};
    b.by_static = b.by_static || !world_.checker().fits(pose, margin);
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
  if (!params_.dwa.predict_moving) out = world_.movers().oracle(sensed, t_, steps, dt, true);  // frozen where seen
  else if (params_.prediction == PredictionSource::Oracle) out = world_.movers().oracle(sensed, t_, steps, dt, false);
  else out = tracker_.predict(t_, steps, dt, params_.sensing, &world_.grid());
  inflate(out, params_.sensing.room);
  return out;
}

bool Simulation::replan(bool with_movers) {
  ++replans_;
  // Plan around what the robot knows now: the static obstacles, and the movers in range.
  OccupancyGrid known = world_.grid();
  if (with_movers) {
    for (const Sighting& s : world_.movers().sensed(t_, state_.pose, params_.dwa.sensing_range, world_.grid())) {
      for (const auto& [centre, radius] : covering_discs(s, s.pose)) {
        StaticObstacle disc;
        disc.centre = centre;
        disc.radius = radius + 0.1;
        burn_into(known, disc);
      }
    }
  }
  const PlanningMap planning(*map_, std::move(known));  // only what the obstacles change is computed again
  RoutePlanner planner(planning);
  std::vector<Point2> path = plan_run_route(planner, {state_.pose.x, state_.pose.y}, goal_, params_);
  if (path.empty()) return false;
  route_.set(std::move(path));
  progress_.restart(route_.length(), t_);
  recovery_.start(world_.checker(), params_.robot, state_, route_.path());
  return true;
}

Frame Simulation::step() {
  if (done()) return last_;
  const FusionParams& f = params_.fusion;
  const Point2 here{state_.pose.x, state_.pose.y};

  // 1. Sense and predict.
  const std::vector<Sighting> seen = world_.movers().sensed(t_, state_.pose, params_.dwa.sensing_range, world_.grid());
  for (const Sighting& s : seen) tracker_.observe(s);
  const std::vector<PredictedDisc> predicted = predict(seen);

  // 2. Progress along the route, and the carrot ahead of it.
  route_.update(here);
  const std::vector<Point2>& path = route_.path();
  const std::size_t carrot = route_.carrot(f.lookahead, f.blocked_lookahead, [&](std::size_t i) {
    return !world_.checker().fits({path[i].x, path[i].y, route_.heading(i)}, params_.robot.margin);
  });
  const Point2 sub_goal = path[carrot];
  const Blockage blockage = path_ahead_blocked(predicted);
  // A static obstacle the route runs into is seen: plan round it now, once for each change
  // of the static obstacles, rather than drive up to it and get stuck.
  if (blockage.by_static && statics_seen_ != world_.statics_version() && !progress_.stopping() && replans_ < f.max_replans) {
    statics_seen_ = world_.statics_version();
    replan(false);
  }

  Frame frame;
  frame.step = step_;
  if (distance(here, goal_) <= f.goal_tolerance) {
    status_ = RunStatus::Reached;
    time_to_goal_ = t_;
    state_.v = state_.w = 0.0;
  } else {
    // 3. One DWA cycle, then the safety layer (or a brake, or a manoeuvre first).
    command(frame, sub_goal, blockage.by_static || blockage.by_moving, predicted);
    // 4. Apply it through the tracks on the plant's ground; the movers move on meanwhile.
    drive(frame.v, frame.w);
    // 5. Stuck: brake to a standstill, then replan (see ProgressWatch).
    watch_progress(blockage, frame.admissible);
    if (t_ >= params_.max_time && status_ == RunStatus::Running) status_ = RunStatus::Timeout;
  }
  check_contact();
  describe(frame, carrot, sub_goal, blockage.by_static || blockage.by_moving);
  last_ = frame;
  return frame;
}

void Simulation::command(Frame& frame, Point2 sub_goal, bool blocked, const std::vector<PredictedDisc>& predicted) {
  const FusionParams& f = params_.fusion;
  const RobotParams& rp = params_.robot;
  const Point2 here{state_.pose.x, state_.pose.y};
  const double reach = rp.v_max * params_.dwa.horizon + params_.dwa.max_deviation + 1.0;
  DwaInput in;
  in.state = state_;
  in.sub_goal = sub_goal;
  in.world = &world_.checker();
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
  if (progress_.stopping()) {
    // Stuck: brake as hard as allowed, whatever the DWA would do.
    recovery_.stop();
    double v = 0.0, w = 0.0;
    brake_along_arc(state_.v, state_.w, rp.a_v * rp.dt, rp.a_w * rp.dt, v, w);
    override_with(v, w);
  } else {
    // The route starts behind the robot: turn on the spot or back up first; then the DWA.
    // Either way the safety layer has the last word. A manoeuvre it holds back (a mover's room
    // where the body would swing) ends, and the DWA, which sees the movers, drives on: it may
    // find a move that makes room, where waiting for the turn would wait for good beside a
    // vehicle that waits for the robot.
    const std::span<const Point2> ahead = std::span(route_.path()).subspan(route_.progress());
    recovery_.watch(world_.checker(), rp, state_, ahead);
    bool manoeuvre = recovery_.command(world_.checker(), rp, state_, ahead, recovery);
    if (manoeuvre) {
      safe = safety_.filter(state_, recovery.v, recovery.w, world_.checker(), predicted);
      // Held back: less than a tenth of it passed (slowed, a turn still creeps round); a
      // manoeuvre's own standing command, as it ends, is not.
      manoeuvre = std::abs(safe.v) > 0.1 * std::abs(recovery.v) || std::abs(safe.w) > 0.1 * std::abs(recovery.w) ||
                  at_rest(recovery.v, recovery.w);
      if (!manoeuvre) recovery_.stop();
    }
    if (manoeuvre) {
      override_with(recovery.v, recovery.w);
      choice.admissible = true;
    } else {
      safe = safety_.filter(state_, choice.best.v, choice.best.w, world_.checker(), predicted);
    }
    safe = resume_.apply(state_, safe);
    choice.v = safe.v;
    choice.w = safe.w;
  }
  frame.v = choice.v;  // the command; describe() puts the state the plant reached
  frame.w = choice.w;
  frame.safety = safe.action;
  frame.ttc = safe.ttc;
  frame.chosen = std::move(choice.best);
  frame.candidates = std::move(choice.candidates);
  frame.admissible = choice.admissible;
}

void Simulation::drive(double v, double w) {
  const RobotParams& rp = params_.robot;
  const Pose2 before = state_.pose;
  world_.movers().step(t_, rp.dt, before, world_.router());
  rp.plant_rates(v, w, state_.v, state_.w);
  state_.pose = advance(state_.pose, state_.v, state_.w, rp.dt);
  t_ += rp.dt;
  ++step_;
  recorder_.drove({before.x, before.y}, state_, route_.deviation({state_.pose.x, state_.pose.y}), rp.dt);
}

void Simulation::watch_progress(const Blockage& blockage, bool admissible) {
  const FusionParams& f = params_.fusion;
  const bool for_movers = blockage.by_moving && !blockage.by_static && std::abs(state_.v) < kRestSpeed;
  if (progress_.update(admissible, route_.remaining({state_.pose.x, state_.pose.y}), for_movers, t_, f)) {
    recorder_.waited(params_.robot.dt);
  }
  if (!progress_.came_to_rest(state_.v, state_.w)) return;
  // Only a way the static world closes ends the run blocked. With no way round the movers as
  // they stand, or out of replans, the robot keeps the route round the statics and tries
  // again after a while (a yielding vehicle and the robot each waiting for the other).
  const bool may_replan = replans_ < f.max_replans;
  if (may_replan && replan(true)) return;
  if (may_replan && !replan(false)) status_ = RunStatus::Blocked;
  else progress_.retry_at(t_ + f.replan_retry);
}

void Simulation::check_contact() {
  // Ground truth: the footprint against everything, at the new time, by the clearance rule
  // with no margin (a contact is a gap of 0).
  last_.min_gap = world_.checker().gap(state_.pose, kGapCap);
  if (last_.min_gap <= 0.0 && status_ != RunStatus::Collided) {
    status_ = RunStatus::Collided;
    collided_with_ = map_->checker().fits(state_.pose, 0.0) ? "static" : "map";
  }
  recorder_.gap(last_.min_gap);
  const std::vector<Movers::Gap> gaps = world_.movers().gaps(params_.robot.footprint, state_.pose, t_, kGapCap);
  for (const Movers::Gap& g : gaps) last_.min_gap = std::min(last_.min_gap, g.gap);
  // A contact that is the robot's fault ends the run; one with a standing robot does not.
  if (recorder_.contacts(gaps, state_, t_) && status_ != RunStatus::Collided) {
    status_ = RunStatus::Collided;
    collided_with_ = "moving";
  }
}

void Simulation::describe(Frame& frame, std::size_t carrot, Point2 sub_goal, bool blocked) const {
  frame.t = t_;
  frame.pose = state_.pose;
  frame.v = state_.v;
  frame.w = state_.w;
  const std::vector<Sighting> sensed_now = world_.movers().sensed(t_, state_.pose, params_.dwa.sensing_range, world_.grid());
  auto seen_now = [&](int id) {
    return std::any_of(sensed_now.begin(), sensed_now.end(), [&](const Sighting& s) { return s.id == id; });
  };
  for (const MovingObstacle& o : world_.movers().scripted()) frame.moving.push_back({o.id, o.position_at(t_), o.radius, seen_now(o.id)});
  for (std::size_t i = 0; i < world_.movers().agents().size(); ++i) frame.agents.push_back(world_.movers().agents().state(i));
  frame.sub_goal_index = static_cast<int>(carrot);
  frame.sub_goal = sub_goal;
  frame.path_blocked = blocked;
  frame.path_version = route_.version();
  frame.min_gap = last_.min_gap;
  frame.status = status_;
}

double Simulation::survivability() const {
  Movers movers = world_.movers();
  const AgentRouter router = world_.router();
  const double dt = params_.robot.dt;
  for (double t = t_; t < params_.max_time; t += dt) {
    for (const Movers::Gap& g : movers.gaps(params_.robot.footprint, state_.pose, t, kGapCap)) {
      if (g.gap <= 0.0) return t - t_;
    }
    movers.step(t, dt, state_.pose, router);
  }
  return params_.max_time - t_;
}

RunMetrics Simulation::metrics() const {
  RunMetrics m;
  m.status = status_;
  m.collided_with = collided_with_;
  m.time_s = t_;
  m.time_to_goal_s = status_ == RunStatus::Reached ? time_to_goal_ : 0.0;
  m.replans = replans_;
  recorder_.fill(m);
  return m;
}

void Simulation::add_static_obstacle(const StaticObstacle& o) { world_.add_static(o, t_); }
void Simulation::add_moving_obstacle(MovingObstacle o) { world_.add_moving(std::move(o), t_); }
void Simulation::add_agent(AgentSpec a) { world_.add_agent(a, t_); }
void Simulation::move_obstacle(int id, Point2 position) { world_.move(id, position, t_); }
void Simulation::remove_obstacle(int id) { world_.remove(id, t_); }

}  // namespace drift
