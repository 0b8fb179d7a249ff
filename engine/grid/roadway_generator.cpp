#include "engine/grid/roadway_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "engine/core/engine_error.hpp"
#include "engine/core/seeded_random.hpp"

namespace drift {

namespace {


struct Segment {
  Point2 a, b;
  double half_width;
  std::size_t roadway;
};

class Builder {
 public:
  explicit Builder(const RoadwayGeneratorParams& p) : p_(p), rng_(p.seed) {
    layout_.extent_x_m = p.extent_x_m;
    layout_.extent_y_m = p.extent_y_m;
    margin_ = 0.5 * p.max_width_m + 1.0;
  }

  // A working face: roughly parallel main roadways across the area, crosscuts joining
  // neighbouring mains (the loops), then dead-end drifts off both.
  RoadwayLayout build() {
    const int mains = std::max(2, static_cast<int>(std::lround(p_.extent_y_m / 32.0)));
    const double band = (p_.extent_y_m - 2.0 * margin_) / mains;
    for (int i = 0; i < mains; ++i) main_roadway(margin_ + (i + 0.5) * band, band);
    for (int i = 0; i + 1 < mains; ++i) crosscuts(main_ids_[i], main_ids_[i + 1]);
    const int drifts = std::max(2, static_cast<int>(p_.extent_x_m * p_.extent_y_m * p_.branch_density));
    for (int i = 0; i < drifts * 6 && grown_ < drifts; ++i) drift();
    return layout_;
  }

 private:
  // Widths cluster near the mean: a triangular distribution with its mode placed so the
  // mean is mean_width, clamped to the range.
  double width() {
    const double lo = p_.min_width_m, hi = p_.max_width_m;
    const double mode = std::clamp(3.0 * p_.mean_width_m - lo - hi, lo, hi);
    const double u = rng_.uniform(0.0, 1.0);
    const double f = (mode - lo) / (hi - lo);
    return u < f ? lo + std::sqrt(u * (hi - lo) * (mode - lo))
                 : hi - std::sqrt((1.0 - u) * (hi - lo) * (hi - mode));
  }

  bool inside(Point2 q) const {
    return q.x >= margin_ && q.y >= margin_ && q.x <= p_.extent_x_m - margin_ && q.y <= p_.extent_y_m - margin_;
  }

  // The rock left between q's wall and the nearest wall of a roadway other than `self`,
  // or of the segment `except` [m].
  double gap_to_others(Point2 q, double half_width, std::size_t self, std::size_t except) const {
    double best = 1e18;
    for (std::size_t s = 0; s < segments_.size(); ++s) {
      const Segment& seg = segments_[s];
      if (seg.roadway == self || s == except) continue;
      best = std::min(best, point_segment_distance(q, seg.a, seg.b) - seg.half_width - half_width);
    }
    return best;
  }

  std::size_t add_roadway(const std::vector<RoadwayVertex>& vertices) {
    const std::size_t id = layout_.roadways.size();
    for (std::size_t i = 0; i + 1 < vertices.size(); ++i) {
      segments_.push_back({vertices[i].centre, vertices[i + 1].centre,
                           0.5 * std::max(vertices[i].width_m, vertices[i + 1].width_m), id});
    }
    layout_.roadways.push_back({vertices});
    return id;
  }

  // A main roadway from the left margin to the right one, wandering within its band.
  void main_roadway(double y0, double band) {
    const double spread = std::max(0.0, 0.5 * band - 0.5 * p_.max_width_m - 0.5 * p_.pillar_m);
    std::vector<RoadwayVertex> v;
    Point2 at{margin_, y0 + rng_.uniform(-spread, spread)};
    v.push_back({at, width()});
    double heading = 0.0;
    while (at.x < p_.extent_x_m - margin_) {
      heading = std::clamp(heading + rng_.uniform(-0.5, 0.5), -0.6, 0.6);
      const double len = rng_.uniform(8.0, 20.0);
      Point2 next{std::min(p_.extent_x_m - margin_, at.x + len * std::cos(heading)), at.y + len * std::sin(heading)};
      if (std::abs(next.y - y0) > spread) {
        next.y = y0 + std::copysign(spread, next.y - y0);
        heading = 0.0;
      }
      v.push_back({next, width()});
      at = next;
    }
    main_ids_.push_back(add_roadway(v));
  }

  // The point of roadway `id` whose x is closest to x.
  Point2 point_at_x(std::size_t id, double x) const {
    const auto& v = layout_.roadways[id].vertices;
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
      const Point2 a = v[i].centre, b = v[i + 1].centre;
      if (x >= a.x && x <= b.x && b.x > a.x) {
        const double t = (x - a.x) / (b.x - a.x);
        return {x, a.y + t * (b.y - a.y)};
      }
    }
    return v.back().centre;
  }

  // Crosscuts between two mains every 20-45 m, some with a kink; a few are left out.
  void crosscuts(std::size_t lower, std::size_t upper) {
    for (double x = margin_ + rng_.uniform(8.0, 25.0); x < p_.extent_x_m - margin_ - 8.0;
         x += rng_.uniform(20.0, 45.0)) {
      if (rng_.chance(0.2)) continue;
      const Point2 a = point_at_x(lower, x);
      const double x2 = std::clamp(x + rng_.uniform(-10.0, 10.0), margin_, p_.extent_x_m - margin_);
      const Point2 b = point_at_x(upper, x2);
      std::vector<RoadwayVertex> v{{a, width()}};
      if (rng_.chance(0.5)) {
        const double t = rng_.uniform(0.35, 0.65);
        const Point2 kink{a.x + t * (b.x - a.x) + rng_.uniform(-6.0, 6.0), a.y + t * (b.y - a.y)};
        if (inside(kink)) v.push_back({kink, width()});
      }
      v.push_back({b, width()});
      add_roadway(v);
    }
  }

  // A dead-end drift off any roadway: one to three legs with turns, each keeping a pillar
  // from every other roadway; it ends where the next leg would not fit.
  void drift() {
    const std::size_t from_index = rng_.index(segments_.size());
    const Segment from = segments_[from_index];
    const double t = rng_.uniform(0.2, 0.8);
    Point2 at{from.a.x + t * (from.b.x - from.a.x), from.a.y + t * (from.b.y - from.a.y)};
    const double base = std::atan2(from.b.y - from.a.y, from.b.x - from.a.x);
    double heading = base + (rng_.chance(0.5) ? 1 : -1) * rng_.uniform(0.3 * std::numbers::pi, 0.7 * std::numbers::pi);
    std::vector<RoadwayVertex> v{{at, width()}};
    const std::size_t self = layout_.roadways.size();
    const int legs = 1 + static_cast<int>(rng_.index(3));
    for (int leg = 0; leg < legs; ++leg) {
      const double w = width();
      const double h = heading + (leg == 0 ? 0.0 : rng_.uniform(-0.9, 0.9));
      const double len = rng_.uniform(6.0, 16.0);
      const Point2 next{at.x + len * std::cos(h), at.y + len * std::sin(h)};
      if (!inside(next)) break;
      // The first leg leaves its parent: only points past the parent's wall count there.
      const double skip = leg == 0 ? from.half_width + 0.5 * w + p_.pillar_m : 0.0;
      bool fits = true;
      for (double s = skip; s <= len + 0.5 * w + p_.pillar_m && fits; s += 0.5) {
        const Point2 q{at.x + s * std::cos(h), at.y + s * std::sin(h)};
        if (gap_to_others(q, 0.5 * w, self, leg == 0 ? from_index : segments_.size()) < p_.pillar_m) fits = false;
      }
      if (!fits) break;
      v.push_back({next, w});
      at = next;
      heading = h;
    }
    if (v.size() >= 2) {
      add_roadway(v);
      ++grown_;
    }
  }

  const RoadwayGeneratorParams& p_;
  SeededRandom rng_;
  RoadwayLayout layout_;
  std::vector<Segment> segments_;
  std::vector<std::size_t> main_ids_;
  double margin_ = 0.0;
  int grown_ = 0;
};

}  // namespace

void RoadwayGeneratorParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, what);
  };
  require(std::isfinite(extent_x_m) && std::isfinite(extent_y_m) && extent_x_m >= 30.0 && extent_y_m >= 20.0 &&
              extent_x_m <= 5000.0 && extent_y_m <= 5000.0,
          "map extent must be between 30 x 20 m and 5000 x 5000 m");
  require(std::isfinite(min_width_m) && std::isfinite(max_width_m) && std::isfinite(mean_width_m) &&
              min_width_m > 0.5 && min_width_m <= mean_width_m && mean_width_m <= max_width_m &&
              max_width_m <= 20.0,
          "widths must satisfy 0.5 < min <= mean <= max <= 20 m");
  require(std::isfinite(pillar_m) && pillar_m >= 0.0 && pillar_m <= 100.0, "pillar_m must be in [0, 100] m");
  require(std::isfinite(branch_density) && branch_density >= 0.0 && branch_density <= 0.01,
          "branch_density must be in [0, 0.01] per m^2");
}

RoadwayLayout generate_roadway_layout(const RoadwayGeneratorParams& params) {
  params.validate();
  return Builder(params).build();
}

}  // namespace drift
