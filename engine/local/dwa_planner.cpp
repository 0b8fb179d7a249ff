#include "engine/local/dwa_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace drift {

namespace {

struct Scored {
  double v, w;
  double goal, vel, obs, dev;
  bool admissible;
  int hit_step;       // first step that touches a moving obstacle, or steps when none
  bool hits_static;   // touches the map or a static obstacle within the horizon
};

// A lower bound of the gap between the robot's circle at p and the static map [m]: the
// DistanceField at p's cell less the farthest p can be from that cell's centre and an
// obstacle square's half diagonal. Outside the map: -1.
double static_gap(const OccupancyGrid& grid, const DistanceField& df, Point2 p, double radius) {
  const double gx = (p.x - grid.origin().x) / grid.resolution();
  const double gy = (p.y - grid.origin().y) / grid.resolution();
  if (!(gx >= 0.0 && gy >= 0.0 && gx < grid.width() && gy < grid.height())) return -1.0;
  const int cx = static_cast<int>(gx), cy = static_cast<int>(gy);
  if (grid.at({cx, cy}) != CellState::Free) return -1.0;
  const double ox = gx - cx - 0.5, oy = gy - cy - 0.5;
  const double off = std::sqrt(ox * ox + oy * oy) * grid.resolution();
  return df.at({cx, cy}) - off - 0.70710678 * grid.resolution() - radius;
}

}  // namespace

DwaPlanner::DwaPlanner(const RobotParams& robot, const DwaParams& params) : robot_(robot), params_(params) {
  params_.validate(robot_);
}

DwaChoice DwaPlanner::choose(const DwaInput& in) const {
  const RobotParams& r = robot_;
  const DwaParams& p = params_;
  DwaChoice out;
  // The dynamic window: speed limits (Vs) intersected with what the motors reach in dt (Vd).
  const double v_lo = std::max(r.v_min, in.state.v - r.a_v * r.dt);
  const double v_hi = std::min(r.v_max, in.state.v + r.a_v * r.dt);
  const double w_lo = std::max(-r.w_max, in.state.w - r.a_w * r.dt);
  const double w_hi = std::min(r.w_max, in.state.w + r.a_w * r.dt);
  const int steps = std::max(1, static_cast<int>(std::lround(p.horizon / r.dt)));
  const double radius = r.radius + p.safety_margin;
  const double cw_dt = r.dt;

  std::vector<double> vs, ws;
  for (double v = v_lo; v <= v_hi + 1e-9; v += p.v_resolution) vs.push_back(std::min(v, v_hi));
  if (vs.empty() || vs.back() < v_hi - 1e-9) vs.push_back(v_hi);
  for (double w = w_lo; w <= w_hi + 1e-9; w += p.w_resolution) ws.push_back(std::min(w, w_hi));
  if (ws.empty() || ws.back() < w_hi - 1e-9) ws.push_back(w_hi);

  // Where each sensed moving obstacle is at each step (predicted) or stays (frozen).
  const std::size_t nobs = in.sensed.size();
  std::vector<Point2> obs_at(nobs * static_cast<std::size_t>(steps));
  for (std::size_t o = 0; o < nobs; ++o) {
    const Point2 now = in.sensed[o]->position_at(in.time);
    for (int k = 0; k < steps; ++k) {
      obs_at[o * steps + k] = p.predict_moving ? in.sensed[o]->position_at(in.time + (k + 1) * r.dt) : now;
    }
  }
  // Where they go after the horizon, for the wait check at each trajectory's end.
  const int wait_steps = p.predict_moving ? static_cast<int>(std::lround(p.wait_check / r.dt)) : 0;
  std::vector<Point2> obs_after(nobs * static_cast<std::size_t>(wait_steps));
  for (std::size_t o = 0; o < nobs; ++o) {
    for (int j = 0; j < wait_steps; ++j) {
      obs_after[o * wait_steps + j] = in.sensed[o]->position_at(in.time + (steps + j + 1) * r.dt);
    }
  }

  std::vector<Scored> scored;
  scored.reserve(vs.size() * ws.size());
  const std::size_t report_every =
      p.max_candidates_reported > 0 ? std::max<std::size_t>(1, vs.size() * ws.size() / p.max_candidates_reported) : 0;
  std::vector<Point2> pts(static_cast<std::size_t>(steps));
  std::size_t index = 0;
  const double m = p.deviation_weight * in.deviation_scale;
  for (double v : vs) {
    for (double w : ws) {
      ++out.samples;
      // Roll out with the heading advanced by a rotation, not a fresh sin/cos per step.
      double x = in.state.pose.x, y = in.state.pose.y;
      double c = std::cos(in.state.pose.theta), s = std::sin(in.state.pose.theta);
      const double cr = std::cos(w * cw_dt), sr = std::sin(w * cw_dt);
      double min_gap = std::numeric_limits<double>::infinity();
      double min_static_gap = std::numeric_limits<double>::infinity();
      double dev_sum = 0.0;
      bool hit = false, hit_static = false;
      int k = 0;
      for (; k < steps; ++k) {
        x += v * r.dt * c;
        y += v * r.dt * s;
        const double nc = c * cr - s * sr;
        s = s * cr + c * sr;
        c = nc;
        const Point2 q{x, y};
        pts[k] = q;
        const double sgap = static_gap(*in.grid, *in.clearance, q, radius);
        double gap = std::min(sgap, min_gap);
        for (std::size_t o = 0; o < nobs; ++o) {
          // A square root only where this obstacle could lower the smallest gap so far.
          const Point2 op = obs_at[o * steps + k];
          const double d2 = (op.x - x) * (op.x - x) + (op.y - y) * (op.y - y);
          const double reach = in.sensed[o]->radius + radius + gap;
          if (d2 < reach * reach) gap = std::min(gap, std::sqrt(d2) - in.sensed[o]->radius - radius);
        }
        if (gap <= 0.0) {
          hit = true;
          hit_static = sgap <= 0.0;
          ++k;
          break;
        }
        min_gap = std::min(min_gap, gap);
        min_static_gap = std::min(min_static_gap, sgap);
        if (in.path_field) dev_sum += in.path_field->distance(q);
      }
      // Stopping at the end must be safe too: no predicted moving obstacle runs over it.
      if (!hit && wait_steps > 0) {
        for (std::size_t o = 0; o < nobs && !hit; ++o) {
          const double reach = in.sensed[o]->radius + radius;
          for (int j = 0; j < wait_steps; ++j) {
            const Point2 op = obs_after[o * wait_steps + j];
            if ((op.x - x) * (op.x - x) + (op.y - y) * (op.y - y) <= reach * reach) {
              hit = true;
              k = steps;
              break;
            }
          }
        }
      }
      // Va: able to brake before the nearest static obstacle on this trajectory. (A moving
      // one is kept off by the filter above; slowing down for it only lets it catch up.)
      const bool brakes =
          !hit && v <= std::sqrt(2.0 * min_static_gap * r.a_v) && std::abs(w) <= std::sqrt(2.0 * min_static_gap * r.a_w);
      const bool ok = !hit && brakes;
      const Point2 end = pts[k - 1];
      scored.push_back({v, w, std::hypot(end.x - in.sub_goal.x, end.y - in.sub_goal.y), r.v_max - v,
                        1.0 / std::max(min_gap, 1e-3), in.path_field ? dev_sum / steps / p.max_deviation : 0.0, ok,
                        hit && !hit_static ? k - 1 : steps, hit_static});
      if (report_every > 0 && index % report_every == 0 && out.candidates.size() < static_cast<std::size_t>(p.max_candidates_reported)) {
        out.candidates.push_back({v, w, std::vector<Point2>(pts.begin(), pts.begin() + k), 0.0, ok});
      }
      ++index;
    }
  }

  // Min-max normalisation of each term over the admissible samples.
  double lo[4], hi[4];
  std::fill(lo, lo + 4, std::numeric_limits<double>::infinity());
  std::fill(hi, hi + 4, -std::numeric_limits<double>::infinity());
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
  double best_cost = std::numeric_limits<double>::infinity();
  for (const Scored& t : scored) {
    if (!t.admissible) continue;
    const double g = cost_of(t);
    if (g < best_cost) {
      best_cost = g;
      best = &t;
    }
  }
  for (Trajectory& t : out.candidates) {
    if (t.admissible) {
      for (const Scored& sc : scored) {
        if (sc.v == t.v && sc.w == t.w) {
          t.cost = cost_of(sc);
          break;
        }
      }
    }
  }
  // With nothing admissible but a moving obstacle closing in, standing still only waits for
  // it: take the trajectory clear of the map that meets it latest (widest gap on ties).
  const Scored* evade = nullptr;
  if (best == nullptr) {
    for (const Scored& t : scored) {
      if (t.hits_static || t.hit_step >= steps) continue;
      if (!evade || t.hit_step > evade->hit_step || (t.hit_step == evade->hit_step && t.obs < evade->obs)) evade = &t;
    }
  }
  if (best == nullptr && evade != nullptr) {
    out.admissible = false;
    out.v = evade->v;
    out.w = evade->w;
  } else if (best == nullptr) {
    // Brake: the largest deceleration the motors allow, turning towards still.
    out.admissible = false;
    out.v = std::max(r.v_min, in.state.v - r.a_v * r.dt);
    out.w = in.state.w > 0 ? std::max(0.0, in.state.w - r.a_w * r.dt) : std::min(0.0, in.state.w + r.a_w * r.dt);
  } else {
    out.admissible = true;
    out.v = best->v;
    out.w = best->w;
  }
  // The chosen trajectory in full.
  out.best.v = out.v;
  out.best.w = out.w;
  out.best.cost = best ? best_cost : 0.0;
  out.best.admissible = out.admissible;
  Pose2 pose = in.state.pose;
  for (int k = 0; k < steps; ++k) {
    pose = {pose.x + out.v * r.dt * std::cos(pose.theta), pose.y + out.v * r.dt * std::sin(pose.theta), pose.theta + out.w * r.dt};
    out.best.points.push_back({pose.x, pose.y});
  }
  return out;
}

}  // namespace drift
