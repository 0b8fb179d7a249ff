#include "engine/grid/mine_level_generator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/engine_error.hpp"
#include "engine/core/seeded_random.hpp"

namespace drift {

void MineLevelParams::validate() const {
  auto bad = [](const std::string& m) { throw EngineError(ErrorCode::InvalidArgument, m); };
  if (!(extent_x_m >= 200 && extent_x_m <= 20000 && extent_y_m >= 100 && extent_y_m <= 20000)) {
    bad("a mine level must be 200-20000 m by 100-20000 m");
  }
  for (const double w : {haulage_width_m, panel_width_m, ventilation_width_m, ramp_width_m}) {
    if (!(w >= 2 && w <= 8)) bad("mine level roadway widths must be 2-8 m");
  }
}

namespace {

constexpr double kRampStrip = 45;     // the ramp's strip at the left end, kept clear [m]
constexpr double kRightStrip = 45;    // the ventilation drifts' strip at the right end [m]
constexpr double kBarrier = 30;       // rock between two panels [m]
constexpr double kEntrySpacing = 22;  // between panel entries, centre to centre [m]

class Level {
 public:
  explicit Level(const MineLevelParams& p) : p_(p), rng_(p.seed) {
    layout_.extent_x_m = p.extent_x_m;
    layout_.extent_y_m = p.extent_y_m;
    margin_ = 0.5 * std::max({p.haulage_width_m, p.panel_width_m, p.ramp_width_m}) + 1.0;
  }

  RoadwayLayout build() {
    const double w = p_.extent_x_m, h = p_.extent_y_m, m = margin_;
    // Two main haulage drifts across the level, with the panels between them.
    y1_ = std::max(m + 40.0, 0.25 * h);
    y2_ = std::min(h - m - 40.0, 0.75 * h);
    if (y2_ - y1_ < 40) y1_ = 0.3 * h, y2_ = 0.7 * h;
    for (const double y : {y1_, y2_}) road({{m, y}, {w - m, y}}, p_.haulage_width_m);
    ramp();
    sublevels();
    panels();
    ventilation();
    return layout_;
  }

 private:
  void road(std::vector<Point2> points, double width) {
    Roadway r;
    for (const Point2 q : points) r.vertices.push_back({q, width});
    layout_.roadways.push_back(std::move(r));
  }

  // From the lower main down to the level's edge in switchbacks 12 m apart, in its own strip.
  void ramp() {
    const double m = margin_, left = m + 6, right = m + kRampStrip - 5;
    std::vector<Point2> v{{m + 25, y1_}};
    double y = y1_ - 12, x = m + 25;
    v.push_back({x, y});
    for (bool to_left = true; y - 12 >= m + 3; to_left = !to_left) {
      x = to_left ? left : right;
      v.push_back({x, y});
      y -= 12;
      v.push_back({x, y});
    }
    road(v, p_.ramp_width_m);
  }

  // Dead-end drifts off the outer sides of the mains every 20-50 m.
  void sublevels() {
    const double m = margin_, from = m + kRampStrip + 10, to = p_.extent_x_m - m - kRightStrip - 5;
    for (const int side : {-1, 1}) {
      const double y0 = side < 0 ? y1_ : y2_;
      const double room = side < 0 ? y1_ - m - 3 : p_.extent_y_m - m - 3 - y2_;
      if (room < 15) continue;
      for (double x = from + rng_.uniform(0, 20); x <= to; x += rng_.uniform(20, 50)) {
        road({{x, y0}, {x, y0 + side * rng_.uniform(15, room)}}, p_.panel_width_m);
      }
    }
  }

  // Room and pillar between the mains: each panel's entries run from its first crosscut to
  // its last; its crosscuts, every 20-50 m, run from main to main through every entry.
  void panels() {
    const double m = margin_, end = p_.extent_x_m - m - kRightStrip - 5;
    const double inner = y2_ - y1_ - 36;
    const int entries = inner < 0 ? 0 : 1 + static_cast<int>(inner / kEntrySpacing);
    for (double xa = m + kRampStrip + 10; xa + 60 <= end;) {
      const double xb = std::min(end, xa + rng_.uniform(150, 300));
      std::vector<double> cuts{xa};
      for (double x = xa + rng_.uniform(20, 50); x < xb - 20; x += rng_.uniform(20, 50)) cuts.push_back(x);
      cuts.push_back(xb);
      for (const double x : cuts) road({{x, y1_}, {x, y2_}}, p_.panel_width_m);
      for (int e = 0; e < entries; ++e) {
        const double y = entries == 1 ? 0.5 * (y1_ + y2_) : y1_ + 18 + e * (inner / (entries - 1));
        road({{xa, y}, {xb, y}}, p_.panel_width_m);
      }
      // Through the barrier pillar to the next panel: a ventilation connection, main to main.
      if (xb + kBarrier + 60 <= end) road({{xb + 10, y1_}, {xb + 20, y2_}}, p_.ventilation_width_m);
      xa = xb + kBarrier;
    }
  }

  // At the right end: a raise joining the mains, and drifts from each main to a shaft at the
  // level's edge.
  void ventilation() {
    const double m = margin_, x = p_.extent_x_m - m - 25;
    road({{x, y1_}, {x, y2_}}, p_.ventilation_width_m);
    if (y1_ - m - 3 >= 15) road({{x + 10, y1_}, {x + 10, m + 3}}, p_.ventilation_width_m);
    if (p_.extent_y_m - m - 3 - y2_ >= 15) road({{x + 10, y2_}, {x + 10, p_.extent_y_m - m - 3}}, p_.ventilation_width_m);
  }

  const MineLevelParams& p_;
  SeededRandom rng_;
  RoadwayLayout layout_;
  double margin_ = 0, y1_ = 0, y2_ = 0;
};

}  // namespace

RoadwayLayout generate_mine_level(const MineLevelParams& params) {
  params.validate();
  return Level(params).build();
}

}  // namespace drift
