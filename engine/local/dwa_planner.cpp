#include "engine/local/dwa_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/local/rollout.hpp"
#include "engine/robot/footprint_gap.hpp"

namespace drift {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Gaps beyond this count as this in the obstacle term: farther obstacles do not matter [m].
constexpr double kGapCap = 1.0;

struct Scored {
  double v, w;  // target
  double goal, vel, obs, dev;
  bool admissible;
  int hit_step;       // first step that touches a moving obstacle, or steps when none
  bool hits_static;   // breaks the clearance rule against the world within the horizon
  bool evadable;      // a moving obstacle stops it, but the world does not: clear of it over the
                      // whole horizon and able to brake before it (Va), so it may be driven to evade
};

// The sampled targets: every dv, dw over what the robot reaches within the target window,
// within the tracks' limit, and the brake to a standstill.
std::vector<std::pair<double, double>> targets(const RobotParams& r, const DwaParams& p, const RobotState& s) {
  const double v_lo = std::max(r.v_min, s.v - r.a_v * p.target_window);
  const double v_hi = std::min(r.v_max, s.v + r.a_v * p.target_window);
  const double w_lo = std::max(-r.w_max, s.w - r.a_w * p.target_window);
  const double w_hi = std::min(r.w_max, s.w + r.a_w * p.target_window);
  std::vector<double> vs, ws;
  for (double v = v_lo; v <= v_hi + 1e-9; v += p.v_resolution) vs.push_back(std::min(v, v_hi));
  if (vs.empty() || vs.back() < v_hi - 1e-9) vs.push_back(v_hi);
  for (double w = w_lo; w <= w_hi + 1e-9; w += p.w_resolution) ws.push_back(std::min(w, w_hi));
  if (ws.empty() || ws.back() < w_hi - 1e-9) ws.push_back(w_hi);
  std::vector<std::pair<double, double>> out;
  out.reserve(vs.size() * ws.size() + 1);
  bool brake = false;
  for (double v : vs) {
    const double limit = r.w_limit(v) + 1e-12;
    for (double w : ws) {
      if (std::abs(w) > limit) continue;
      out.emplace_back(v, w);
      brake |= v == 0.0 && w == 0.0;
    }
  }
  if (!brake) out.emplace_back(0.0, 0.0);
  return out;
}

}  // namespace

DwaPlanner::DwaPlanner(const RobotParams& robot, const DwaParams& params) : robot_(robot), params_(params) {
  params_.validate(robot_);
}

DwaChoice DwaPlanner::choose(const DwaInput& in) const {
  const RobotParams& r = robot_;
  const DwaParams& p = params_;
  const Footprint& fp = r.footprint;
  const double outer = fp.circumscribed_radius();
  const FootprintChecker& world = *in.world;
  DwaChoice out;
  const int steps = std::max(1, static_cast<int>(std::lround(p.horizon / r.dt)));
  const Pose2 here = in.state.pose;

  // Per step, the predicted discs that may come within the gap cap of some trajectory (the
  // robot is at most v_reach k dt from here at step k).
  const std::size_t nobs = in.movers.size();
  // A mover the robot is already closer to than its margin is checked at its present size:
  // the growth of the uncertainty would otherwise outrun any move away from it (a robot
  // starting from rest gains millimetres in the first periods), and leave nothing admissible.
  // Such a mover only rules out the points that come closer to it than the robot is now:
  // the way out stays open.
  // (closer_than, the rule shared with the safety layer.)
  std::vector<double> floor(nobs);
  for (std::size_t o = 0; o < nobs; ++o) floor[o] = closer_than(fp, here, in.movers[o], r.margin);
  auto disc_at = [&](std::size_t o, int k) {
    const PredictedDisc& d = in.movers[o];
    const std::size_t i = std::min(static_cast<std::size_t>(k), d.at.size() - 1);
    return std::make_pair(d.at[i], std::isinf(floor[o]) ? d.radius[i] : d.radius_now);
  };
  struct Near {
    Point2 at;
    double radius;
    double floor;  // a gap below the margin hits only when the centres are closer than this too
  };
  std::vector<std::vector<Near>> near(static_cast<std::size_t>(steps));
  const double v_reach = std::max({std::abs(in.state.v), r.v_max, -r.v_min});
  for (std::size_t o = 0; o < nobs; ++o) {
    if (in.movers[o].at.empty()) continue;
    for (int k = 0; k < steps; ++k) {
      const auto [at, radius] = disc_at(o, k);
      const double far = std::hypot(at.x - here.x, at.y - here.y) - v_reach * (k + 1) * r.dt - radius - outer;
      if (far < kGapCap) near[k].push_back({at, radius, floor[o]});
    }
  }
  // After the horizon, for the wait check at each trajectory's end: each disc's positions
  // lie in a circle, and an end outside it (by the disc, the body and the margin) needs no
  // closer look.
  const int wait_steps = p.predict_moving ? static_cast<int>(std::lround(p.wait_check / r.dt)) : 0;
  struct Circle {
    Point2 centre;
    double radius = 0.0;
  };
  std::vector<Circle> after_bound(nobs);
  for (std::size_t o = 0; o < nobs && wait_steps > 0; ++o) {
    if (in.movers[o].at.empty()) continue;
    const Point2 a = disc_at(o, steps).first, b = disc_at(o, steps + wait_steps - 1).first;
    Circle& c = after_bound[o];
    c.centre = {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    for (int j = 0; j < wait_steps; ++j) {
      const auto [q, radius] = disc_at(o, steps + j);
      c.radius = std::max(c.radius, std::hypot(q.x - c.centre.x, q.y - c.centre.y) + radius);
    }
  }

  // The margin every point keeps from the world: the robot's, or the gap it has now if that is less.
  double margin = world.gap(here, r.margin + 1e-9);
  margin = std::max(0.0, std::min(margin, r.margin) - 1e-6);
  const double mover_margin = std::max(0.0, r.margin - 1e-6);

  const auto window = targets(r, p, in.state);
  std::vector<Scored> scored;
  scored.reserve(window.size());
  const std::size_t report_every =
      p.max_candidates_reported > 0 ? std::max<std::size_t>(1, window.size() / p.max_candidates_reported) : 0;
  std::vector<RolloutPoint> pts(static_cast<std::size_t>(steps));
  const double m = p.deviation_weight * in.deviation_scale;
  for (std::size_t index = 0; index < window.size(); ++index) {
    const auto [vt, wt] = window[index];
    ++out.samples;
    Rollout roll(r, here, in.state.v, in.state.w, vt, wt);
    const bool reported = report_every > 0 && index % report_every == 0 &&
                          out.candidates.size() < static_cast<std::size_t>(p.max_candidates_reported);
    double min_gap = kInf, min_static_gap = kInf, dev_sum = 0.0, travelled = 0.0;
    bool hit = false, hit_static = false;
    int k = 0;
    RolloutPoint end{};
    for (; k < steps; ++k) {
      const RolloutPoint q = end = roll.next();
      if (reported) pts[k] = q;
      const Pose2 pose{q.x, q.y, q.theta};
      // The clearance rule against the world: the distance field first, the polygon only near walls.
      double sgap = world.gap_lower_bound(pose);
      if (sgap <= margin) sgap = world.fits(pose, margin, q.c, q.s) ? margin + 1e-9 : 0.0;
      // Nested, not std::min's list form: the sanitizer build makes that a call at every point.
      double gap = std::min(std::min(sgap, min_gap), kGapCap);
      // First, without branches, whether any obstacle comes within the gap so far of the
      // circumscribed circle; most points have none.
      const std::vector<Near>& here_near = near[k];
      int close = 0;
      for (const Near& n : here_near) {
        const double reach = n.radius + outer + std::max(gap, mover_margin);
        const double dx = n.at.x - q.x, dy = n.at.y - q.y;
        close |= dx * dx + dy * dy < reach * reach;
      }
      bool mover_hit = false;
      for (std::size_t o = 0; close && o < here_near.size(); ++o) {
        // The circumscribed circle bounds the gap from below; only a bound within the margin
        // needs the exact footprint.
        const Near& n = here_near[o];
        const double reach = n.radius + outer + std::max(gap, mover_margin);
        const double d2 = (n.at.x - q.x) * (n.at.x - q.x) + (n.at.y - q.y) * (n.at.y - q.y);
        if (d2 >= reach * reach) continue;
        const double lower = std::sqrt(d2) - n.radius - outer;
        const double g = lower > mover_margin ? lower : gap_to_disc(fp, pose, q.c, q.s, n.at, n.radius, mover_margin + 1e-9);
        mover_hit = mover_hit || (g <= mover_margin && std::sqrt(d2) < n.floor);
        gap = std::min(gap, std::max(g, 0.0));
      }
      if (sgap <= margin || mover_hit) {
        hit = true;
        hit_static = sgap <= margin;
        ++k;
        break;
      }
      travelled += std::abs(q.v) * r.dt;
      min_gap = std::min(min_gap, gap);
      min_static_gap = std::min(min_static_gap, sgap);
      if (in.path_field) dev_sum += in.path_field->distance({q.x, q.y});
    }
    // A trajectory stopped by a mover may still be the way out of its path: the rest of it is
    // checked against the world alone, with Va, so evading never drives into a wall.
    bool evadable = false;
    if (hit && !hit_static) {
      double t_travelled = travelled, t_static_gap = min_static_gap;
      bool clear = true;
      for (int j = k - 1; j < steps && clear; ++j) {
        const RolloutPoint q = j == k - 1 ? end : roll.next();
        const Pose2 pose{q.x, q.y, q.theta};
        double sgap = world.gap_lower_bound(pose);
        if (sgap <= margin) sgap = world.fits(pose, margin, q.c, q.s) ? margin + 1e-9 : 0.0;
        clear = sgap > margin;
        t_travelled += std::abs(q.v) * r.dt;
        t_static_gap = std::min(t_static_gap, sgap);
      }
      const double d = t_travelled + (std::isfinite(t_static_gap) ? t_static_gap : 0.0);
      evadable = clear && std::abs(vt) <= std::sqrt(2.0 * d * r.a_v) + 1e-12 && std::abs(wt) <= std::sqrt(2.0 * d * r.a_w) + 1e-12;
    }
    // Stopping at the end must be safe too: no predicted moving obstacle runs over it.
    if (!hit && wait_steps > 0) {
      const Pose2 last{end.x, end.y, end.theta};
      for (std::size_t o = 0; o < nobs && !hit; ++o) {
        if (in.movers[o].at.empty()) continue;
        const Circle& bound = after_bound[o];
        const double far = bound.radius + outer + mover_margin;
        if ((end.x - bound.centre.x) * (end.x - bound.centre.x) + (end.y - bound.centre.y) * (end.y - bound.centre.y) >
            far * far) {
          continue;
        }
        for (int j = 0; j < wait_steps; ++j) {
          const auto [op, radius] = disc_at(o, steps + j);
          const double reach = radius + outer + mover_margin;
          if ((op.x - end.x) * (op.x - end.x) + (op.y - end.y) * (op.y - end.y) >= reach * reach) continue;
          const double g = gap_to_disc(fp, last, end.c, end.s, op, radius, mover_margin + 1e-9);
          const double apart = std::hypot(op.x - end.x, op.y - end.y);
          if (g <= mover_margin && apart < floor[o]) {
            hit = true;
            k = steps;
            break;
          }
        }
      }
    }
    // Va: able to brake before the nearest static obstacle along this trajectory (all of it
    // checked free, and the gap beyond its end).
    const double d = travelled + (std::isfinite(min_static_gap) ? min_static_gap : 0.0);
    const bool brakes = !hit && std::abs(vt) <= std::sqrt(2.0 * d * r.a_v) + 1e-12 &&
                        std::abs(wt) <= std::sqrt(2.0 * d * r.a_w) + 1e-12;
    const bool ok = !hit && brakes;
    scored.push_back({vt, wt, std::hypot(end.x - in.sub_goal.x, end.y - in.sub_goal.y),
                      r.v_max - vt, 1.0 / std::max(min_gap, 1e-3),
                      in.path_field ? dev_sum / steps / p.max_deviation : 0.0, ok, hit && !hit_static ? k - 1 : steps,
                      hit_static, evadable});
    if (reported) {
      Trajectory t{vt, wt, {}, 0.0, ok};
      for (int j = 0; j < k; ++j) t.points.push_back({pts[j].x, pts[j].y});
      out.candidates.push_back(std::move(t));
    }
  }

  // Min-max normalisation of each term over the admissible samples.
  double lo[4], hi[4];
  std::fill(lo, lo + 4, kInf);
  std::fill(hi, hi + 4, -kInf);
  for (const Scored& t : scored) {
    if (!t.admissible) continue;
    ++out.admissible_count;
    const double terms[4] = {t.goal, t.vel, t.obs, t.dev};
    for (int i = 0; i < 4; ++i) {
      lo[i] = std::min(lo[i], terms[i]);
      hi[i] = std::max(hi[i], terms[i]);
    }
  }
  const double weight[4] = {p.goal_weight, p.velocity_weight, p.obstacle_weight, m};
  auto cost_of = [&](const Scored& t) {
    const double terms[4] = {t.goal, t.vel, t.obs, t.dev};
    double g = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double span = hi[i] - lo[i];
      g += weight[i] * (span > 1e-12 ? (terms[i] - lo[i]) / span : 0.0);
    }
    return g;
  };
  const Scored* best = nullptr;
  double best_cost = kInf;
  for (const Scored& t : scored) {
    if (!t.admissible) continue;
    const double g = cost_of(t);
    if (g < best_cost) {
      best_cost = g;
      best = &t;
    }
  }
  for (Trajectory& t : out.candidates) {
    if (!t.admissible) continue;
    for (const Scored& sc : scored) {
      if (sc.v == t.v && sc.w == t.w) {
        t.cost = cost_of(sc);
        break;
      }
    }
  }
  // With nothing admissible but a moving obstacle closing in, standing still only waits for
  // it: take the trajectory clear of the world (and able to brake before it) that meets it
  // latest (widest gap on ties).
  const Scored* evade = nullptr;
  if (best == nullptr) {
    for (const Scored& t : scored) {
      if (!t.evadable || t.hit_step >= steps) continue;
      if (!evade || t.hit_step > evade->hit_step || (t.hit_step == evade->hit_step && t.obs < evade->obs)) evade = &t;
    }
  }
  double vt = 0.0, wt = 0.0;
  if (best != nullptr) {
    out.admissible = true;
    vt = best->v, wt = best->w;
  } else if (evade != nullptr) {
    vt = evade->v, wt = evade->w;
  }
  // Braking (no choice) is the rollout towards a standstill.
  rollout(r, here, in.state.v, in.state.w, vt, wt, steps, pts.data());
  out.v = pts[0].v;
  out.w = pts[0].w;
  out.best.v = vt;
  out.best.w = wt;
  out.best.cost = best ? best_cost : 0.0;
  out.best.admissible = out.admissible;
  for (const RolloutPoint& q : pts) out.best.points.push_back({q.x, q.y});
  return out;
}

}  // namespace drift
