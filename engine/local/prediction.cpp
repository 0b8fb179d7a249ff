#include "engine/local/prediction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/core/engine_error.hpp"
#include "engine/robot/footprint_gap.hpp"

namespace drift {

namespace {
constexpr double kBendStep = 10.0 * std::numbers::pi / 180.0;  // a predicted track bends in these steps [rad]
constexpr double kMaxBend = 0.5 * std::numbers::pi;            // and at most this much at once [rad]
constexpr double kMaxTurnRate = 1.0;                            // a turn rate fitted is held to this [rad/s]
constexpr double kMaxSwing = 0.5 * std::numbers::pi;             // and turns a track at most this far [rad]
constexpr double kStill = 0.05;                                 // a mover slower than this stands [m/s]
}  // namespace

void PredictionParams::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, std::string("prediction: ") + what);
  };
  require(std::isfinite(history) && history >= 0.1 && history <= 10.0, "history must be in [0.1, 10] s");
  require(std::isfinite(growth) && growth >= 0.0 && growth <= 5.0, "growth must be in [0, 5] m/s");
  require(std::isfinite(max_growth) && max_growth >= 0.0 && max_growth <= 10.0, "max_growth must be in [0, 10] m");
  require(std::isfinite(forget) && forget >= 0.0 && forget <= 60.0, "forget must be in [0, 60] s");
  require(std::isfinite(room) && room >= 0.0 && room <= 5.0, "room must be in [0, 5] m");
}

std::vector<std::pair<Point2, double>> covering_discs(const Sighting& s, Pose2 at) {
  if (!s.rectangle) return {{{at.x, at.y}, s.radius}};
  // Three discs along the body, each covering a third of it.
  const double piece = s.length / 3.0, r = 0.5 * std::hypot(piece, s.width);
  const double c = std::cos(at.theta), sn = std::sin(at.theta);
  std::vector<std::pair<Point2, double>> out;
  for (int i = -1; i <= 1; ++i) out.push_back({{at.x + c * i * piece, at.y + sn * i * piece}, r});
  return out;
}

std::vector<Point2> outline_points(const Sighting& s) {
  std::vector<Point2> out;
  const double c = std::cos(s.pose.theta), sn = std::sin(s.pose.theta);
  if (s.rectangle) {
    for (const double u : {-0.5, 0.0, 0.5}) {
      for (const double v : {-0.5, 0.0, 0.5}) {
        if (u == 0.0 && v == 0.0) continue;
        const double along = u * s.length, across = v * s.width;
        out.push_back({s.pose.x + c * along - sn * across, s.pose.y + sn * along + c * across});
      }
    }
    return out;
  }
  for (int i = 0; i < 8; ++i) {
    const double a = s.pose.theta + i * std::numbers::pi / 4.0;
    out.push_back({s.pose.x + s.radius * std::cos(a), s.pose.y + s.radius * std::sin(a)});
  }
  return out;
}

void MoverTracker::observe(const Sighting& s) {
  std::vector<Sighting>& track = tracks_[s.id];
  track.push_back(s);
  // Ten seconds of sightings is more than any fit looks at.
  while (!track.empty() && track.front().t < s.t - 10.0) track.erase(track.begin());
}

std::vector<PredictedDisc> MoverTracker::predict(double now, int steps, double dt, const PredictionParams& p,
                                                 const OccupancyGrid* world) const {
  std::vector<PredictedDisc> out;
  for (const auto& [id, track] : tracks_) {
    if (track.empty() || now - track.back().t > p.forget) continue;
    // Least-squares fits over the recent sightings, in one pass: the velocity (none from a
    // single one), and a turn rate from their headings unwrapped (constant turn rate and
    // velocity: a vehicle swinging out of a side roadway keeps swinging for a while).
    double vx = 0.0, vy = 0.0, turn_rate = 0.0;
    double lag = 0.0;  // how far back the fitted velocity's heading is from now [s]
    {
      double st = 0, sx = 0, sy = 0, sh = 0, stt = 0, stx = 0, sty = 0, sth = 0;
      double h = track.back().pose.theta, prev = h;
      int n = 0;
      for (auto it = track.rbegin(); it != track.rend() && track.back().t - it->t <= p.history + 1e-9; ++it) {
        const double t = it->t - track.back().t;
        h += std::remainder(it->pose.theta - prev, 2.0 * std::numbers::pi);
        prev = it->pose.theta;
        st += t, sx += it->pose.x, sy += it->pose.y, sh += h;
        stt += t * t, stx += t * it->pose.x, sty += t * it->pose.y, sth += t * h;
        ++n;
      }
      const double den = n * stt - st * st;
      if (n >= 2 && den > 1e-12) {
        vx = (n * stx - st * sx) / den;
        vy = (n * sty - st * sy) / den;
      }
      if (n >= 3 && den > 1e-12) turn_rate = std::clamp((n * sth - st * sh) / den, -kMaxTurnRate, kMaxTurnRate);
      if (n > 0) lag = -st / n;  // a fit over the window gives the velocity at its middle
    }
    const Sighting& last = track.back();
    const double age = now - last.t;
    const double heading = std::hypot(vx, vy) > 0.05 ? std::atan2(vy, vx) : last.pose.theta;
    // The track: on at the fitted speed, turning at the fitted rate (by at most a right angle
    // in all); where the leading edge would leave the roadway it bends, by the
    // least turn that keeps it on free cells (a person or a vehicle follows the roadway round
    // a bend), and holds where no turn within a right angle does (a dead end).
    std::vector<Pose2> poses(static_cast<std::size_t>(steps));
    const double speed = std::hypot(vx, vy);
    const double dir0 = std::atan2(vy, vx) + turn_rate * lag;  // the heading of the motion now
    double dir = dir0;
    Pose2 held{last.pose.x + vx * age, last.pose.y + vy * age, last.rectangle ? last.pose.theta : heading};
    // The leading edge: a disc's radius, or half a vehicle's length, along the motion.
    const double edge = last.rectangle ? 0.5 * last.length : last.radius;
    auto free_at = [&](Point2 q) { return world->is_free_at(q); };
    bool stopped = speed < 1e-9;
    for (int k = 0; k < steps; ++k) {
      if (!stopped) {
        const double step = speed * dt;
        auto next_at = [&](double a) { return Pose2{held.x + std::cos(a) * step, held.y + std::sin(a) * step, held.theta}; };
        auto front_free = [&](double a) {
          const Pose2 n = next_at(a);
          return free_at({n.x + std::cos(a) * edge, n.y + std::sin(a) * edge});
        };
        if (std::abs(dir + turn_rate * dt - dir0) <= kMaxSwing) dir += turn_rate * dt;
        if (p.keep_to_roadway && world && !front_free(dir)) {
          bool turned = false;
          for (double turn = kBendStep; turn <= kMaxBend + 1e-9 && !turned; turn += kBendStep) {
            for (const double a : {dir + turn, dir - turn}) {
              if (!front_free(a)) continue;
              dir = a;
              turned = true;
              break;
            }
          }
          stopped = !turned;
        }
        if (!stopped) {
          held = next_at(dir);
          held.theta = (last.rectangle ? last.pose.theta : dir0) + (dir - dir0);  // a vehicle turns with its track
        }
      }
      poses[k] = held;
    }
    // A mover seen standing still is predicted standing, no bigger than it is seen: its
    // uncertainty grows from when it moves (the next sighting), and a roadway it half blocks
    // stays open past it.
    const bool still = speed < kStill;
    const Pose2 at_now{last.pose.x + vx * age, last.pose.y + vy * age, held.theta};
    const auto now_discs = covering_discs(last, at_now);
    for (std::size_t d = 0; d < now_discs.size(); ++d) {
      PredictedDisc pd;
      pd.source = id;
      pd.now = now_discs[d].first;
      pd.radius_now = now_discs[d].second + std::min(p.max_growth, p.growth * age);
      pd.velocity = {vx, vy};
      pd.at.resize(static_cast<std::size_t>(steps));
      pd.radius.resize(static_cast<std::size_t>(steps));
      for (int k = 0; k < steps; ++k) {
        const auto discs = covering_discs(last, poses[k]);
        pd.at[k] = discs[d].first;
        pd.radius[k] = discs[d].second + std::min(p.max_growth, p.growth * (age + (still ? 0.0 : (k + 1) * dt)));
      }
      out.push_back(std::move(pd));
    }
  }
  return out;
}

void inflate(std::vector<PredictedDisc>& discs, double by) {
  for (PredictedDisc& d : discs) {
    d.radius_now += by;
    for (double& r : d.radius) r += by;
  }
}

PredictedDisc frozen_disc(int source, Point2 at, double radius, int steps) {
  PredictedDisc d;
  d.source = source;
  d.now = at;
  d.radius_now = radius;
  d.at.assign(static_cast<std::size_t>(steps), at);
  d.radius.assign(static_cast<std::size_t>(steps), radius);
  return d;
}

double closer_than(const Footprint& footprint, Pose2 here, const PredictedDisc& d, double margin) {
  return closer_than(footprint, here, d.now, d.radius_now, margin);
}

double closer_than(const Footprint& footprint, Pose2 here, Point2 centre, double radius, double margin) {
  const double gap = gap_to_disc(footprint, here, centre, radius, std::max(margin, 1e-9));
  if (gap >= margin && gap > 0.0) return std::numeric_limits<double>::infinity();
  return std::hypot(centre.x - here.x, centre.y - here.y) - 1e-6;
}

}  // namespace drift
