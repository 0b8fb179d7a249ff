#include "engine/cloud/roadway_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <unordered_map>

#include "engine/core/engine_error.hpp"
#include "engine/core/seeded_random.hpp"

namespace drift {

namespace {

constexpr double kScannerHeight = 1.0;  // [m] above the floor

// Scan positions along the roadways; the far half of some dead ends is left out.
std::vector<Point2> scan_positions(const RoadwayLayout& layout, const RoadwayCloudParams& p, SeededRandom& rng) {
  std::vector<Point2> out;
  for (std::size_t r = 0; r < layout.roadways.size(); ++r) {
    const auto& v = layout.roadways[r].vertices;
    double length = 0.0;
    for (std::size_t i = 1; i < v.size(); ++i) length += std::hypot(v[i].centre.x - v[i - 1].centre.x, v[i].centre.y - v[i - 1].centre.y);
    // A dead end: its last vertex is clear of every other roadway.
    bool dead_end = r > 0;
    for (std::size_t o = 0; o < layout.roadways.size() && dead_end; ++o) {
      if (o == r) continue;
      const auto& w = layout.roadways[o].vertices;
      for (std::size_t i = 1; i < w.size(); ++i) {
        if (point_segment_distance(v.back().centre, w[i - 1].centre, w[i].centre) < 6.0) dead_end = false;
      }
    }
    const double stop = dead_end && rng.uniform() < p.unscanned_dead_ends ? 0.35 * length : length;
    double at = 0.0, walked = 0.0;
    for (std::size_t i = 1; i < v.size(); ++i) {
      const Point2 a = v[i - 1].centre, b = v[i].centre;
      const double seg = std::hypot(b.x - a.x, b.y - a.y);
      while (at <= walked + seg && at <= stop) {
        const double t = seg > 0 ? (at - walked) / seg : 0.0;
        out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        at += p.scan_spacing;
      }
      walked += seg;
    }
  }
  return out;
}

class ScanIndex {
 public:
  ScanIndex(const std::vector<Point2>& scans, double bucket) : scans_(scans), bucket_(bucket) {
    for (std::size_t i = 0; i < scans.size(); ++i) cells_[key(scans[i])].push_back(i);
  }
  // The nearest scan position within `reach`, or -1.
  long nearest(Point2 q, double reach) const {
    long best = -1;
    double best_d = reach * reach;
    const int r = static_cast<int>(std::ceil(reach / bucket_));
    const long bx = static_cast<long>(std::floor(q.x / bucket_)), by = static_cast<long>(std::floor(q.y / bucket_));
    for (long dy = -r; dy <= r; ++dy) {
      for (long dx = -r; dx <= r; ++dx) {
        const auto it = cells_.find(((bx + dx) << 32) ^ ((by + dy) & 0xffffffff));
        if (it == cells_.end()) continue;
        for (std::size_t i : it->second) {
          const double d = (scans_[i].x - q.x) * (scans_[i].x - q.x) + (scans_[i].y - q.y) * (scans_[i].y - q.y);
          if (d < best_d) {
            best_d = d;
            best = static_cast<long>(i);
          }
        }
      }
    }
    return best;
  }

 private:
  long key(Point2 p) const {
    return (static_cast<long>(std::floor(p.x / bucket_)) << 32) ^ (static_cast<long>(std::floor(p.y / bucket_)) & 0xffffffff);
  }
  const std::vector<Point2>& scans_;
  double bucket_;
  std::unordered_map<long, std::vector<std::size_t>> cells_;
};

struct Clutter {
  bool box;           // vehicle, else an ore heap (a cone)
  Point2 centre;
  double half_x, half_y, height;  // box
  double radius;                  // cone
};

}  // namespace

void RoadwayCloudParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw EngineError(ErrorCode::InvalidArgument, "cloud generator: " + what);
  };
  const double all[] = {height, level_gap, density, near_range, max_range, scan_spacing, range_noise, tilt_x, tilt_y, outlier_fraction,
                        unscanned_dead_ends, resolution};
  for (double v : all) require(std::isfinite(v), "every parameter must be finite");
  require(height >= 2.0 && height <= 10.0, "height must be in [2, 10] m");
  require(density > 0.0 && density <= 20000.0, "density must be in (0, 20000] per m^2");
  require(near_range > 0.0 && near_range < max_range && max_range <= 200.0, "ranges must satisfy 0 < near < max <= 200 m");
  require(scan_spacing >= 0.2 && scan_spacing <= 50.0, "scan_spacing must be in [0.2, 50] m");
  require(range_noise >= 0.0 && range_noise <= 0.5, "range_noise must be in [0, 0.5] m");
  require(std::abs(tilt_x) <= 20.0 && std::abs(tilt_y) <= 20.0, "tilts must be within 20 degrees");
  require(outlier_fraction >= 0.0 && outlier_fraction <= 0.2, "outlier_fraction must be in [0, 0.2]");
  require(unscanned_dead_ends >= 0.0 && unscanned_dead_ends <= 1.0, "unscanned_dead_ends must be in [0, 1]");
  require(resolution >= 0.02 && resolution <= 1.0, "resolution must be in [0.02, 1] m");
  require(std::isfinite(grade_deg) && std::abs(grade_deg) <= 30.0, "grade must be within 30 degrees");
  require(levels >= 1 && levels <= 4, "levels must be in 1..4");
  require(std::isfinite(level_gap) && level_gap >= height + 2.0 && level_gap <= 100.0, "level_gap must be in [height + 2, 100] m");
}

double ramp_height(double x, double extent_x, double grade_deg) {
  const double from = 0.2 * extent_x, length = 0.6 * extent_x;
  return std::tan(grade_deg * std::numbers::pi / 180.0) * std::clamp(x - from, 0.0, length);
}

namespace {

RoadwayLayout turned(const RoadwayLayout& layout) {
  RoadwayLayout t = layout;
  std::swap(t.extent_x_m, t.extent_y_m);
  for (Roadway& r : t.roadways) {
    for (RoadwayVertex& v : r.vertices) std::swap(v.centre.x, v.centre.y);
  }
  return t;
}

}  // namespace

RoadwayCloud generate_roadway_cloud(const RoadwayLayout& base, const RoadwayCloudParams& p) {
  p.validate();
  SeededRandom rng(p.seed);
  RoadwayCloud out;
  out.layout_truth = rasterize_layout(base, p.resolution);
  std::vector<CloudPoint>& pts = out.points;
  for (int level = 0; level < p.levels; ++level) {
    const RoadwayLayout layout = level % 2 == 0 ? base : turned(base);
    const double lift = level * p.level_gap;
    const OccupancyGrid g = level == 0 ? out.layout_truth : rasterize_layout(layout, p.resolution);
    const double res = g.resolution();
    const std::vector<Point2> scans = scan_positions(layout, p, rng);
    const ScanIndex index(scans, 5.0);
    // The floor under (x, y) on this level.
    auto floor_at = [&](double x) { return lift + ramp_height(x, base.extent_x_m, p.grade_deg); };

    // Clutter: a vehicle parked against a wall of the first roadway, ore heaps on others.
    std::vector<Clutter> clutter;
    if (p.clutter && level == 0 && !layout.roadways.empty()) {
      // Against one wall of a roadway, `keep` metres of its width left free.
      auto place = [&](std::size_t r, double f, double size) {
        const auto& v = layout.roadways[r % layout.roadways.size()].vertices;
        const std::size_t i = std::min(v.size() - 2, static_cast<std::size_t>(f * (v.size() - 1)));
        const Point2 a = v[i].centre, b = v[i + 1].centre;
        const double len = std::max(1e-9, std::hypot(b.x - a.x, b.y - a.y));
        const double nx = -(b.y - a.y) / len, ny = (b.x - a.x) / len;
        const double off = std::max(0.0, 0.5 * std::min(v[i].width_m, v[i + 1].width_m) - size - 0.15);
        return Point2{0.5 * (a.x + b.x) + off * nx, 0.5 * (a.y + b.y) + off * ny};
      };
      clutter.push_back({true, place(0, 0.3, 0.6), 0.6, 0.6, 1.6, 0.0});
      clutter.push_back({false, place(1, 0.5, 0.6), 0, 0, 1.0, 0.6});
      clutter.push_back({false, place(2, 0.5, 0.6), 0, 0, 1.0, 0.6});
    }
    auto clutter_height = [&](Point2 q) {
      double z = 0.0;
      for (const Clutter& c : clutter) {
        if (c.box) {
          if (std::abs(q.x - c.centre.x) <= c.half_x && std::abs(q.y - c.centre.y) <= c.half_y) z = std::max(z, c.height);
        } else {
          const double r = std::hypot(q.x - c.centre.x, q.y - c.centre.y);
          if (r < c.radius) z = std::max(z, c.height * (1.0 - r / c.radius));
        }
      }
      return z;
    };

    OccupancyGrid truth(g.width(), g.height(), res, g.origin(), CellState::Occupied);
    const double cell_area = res * res;
    // Heights above this level's floor under (x, y); the scanner is kScannerHeight above it.
    auto emit = [&](double x, double y, double above, Point2 scan) {
      const double base_z = floor_at(scan.x);
      double z = floor_at(x) + above;
      // Range noise along the ray from the scanner.
      const double dx = x - scan.x, dy = y - scan.y, dz = z - (base_z + kScannerHeight);
      const double range = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double e = p.range_noise * rng.normal();
      if (range > 1e-6) {
        x += e * dx / range, y += e * dy / range, z += e * dz / range;
      }
      pts.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z),
                     static_cast<float>(std::max(0.0, 1.0 - range / p.max_range))});
    };
    auto visibility = [&](double range) {
      if (range > p.max_range) return 0.0;
      return range <= p.near_range ? 1.0 : (p.near_range / range) * (p.near_range / range);
    };
    for (int y = 0; y < g.height(); ++y) {
      for (int x = 0; x < g.width(); ++x) {
        if (!g.is_free({x, y})) continue;
        const Point2 c = g.centre_of({x, y});
        const long s = index.nearest(c, p.max_range);
        if (s < 0 || !line_of_sight(g, scans[s], c)) continue;
        const Point2 scan = scans[s];
        const double horizontal = std::hypot(c.x - scan.x, c.y - scan.y);
        const double over = clutter_height(c);
        // Floor (or the clutter's top) and roof.
        const double v_floor = visibility(std::hypot(horizontal, kScannerHeight));
        // Scanned: in sight of a scan position, within range.
        if (over < 0.15) truth.set({x, y}, CellState::Free);
        const double v_roof = visibility(std::hypot(horizontal, p.height - kScannerHeight));
        for (int k = rng.poisson(p.density * cell_area * v_floor); k > 0; --k) {
          const double px = c.x + res * (rng.uniform() - 0.5), py = c.y + res * (rng.uniform() - 0.5);
          emit(px, py, clutter_height({px, py}), scan);
        }
        for (int k = rng.poisson(p.density * cell_area * v_roof); k > 0; --k) {
          emit(c.x + res * (rng.uniform() - 0.5), c.y + res * (rng.uniform() - 0.5), p.height, scan);
        }
        // Walls on the sides of this cell that face rock, just beyond the cell's edge.
        const int nx[4] = {1, -1, 0, 0}, ny[4] = {0, 0, 1, -1};
        for (int d = 0; d < 4; ++d) {
          if (g.is_free({x + nx[d], y + ny[d]})) continue;
          const double wall_x = c.x + nx[d] * 0.8 * res, wall_y = c.y + ny[d] * 0.8 * res;
          const double vw = visibility(std::hypot(horizontal, 0.5 * p.height));
          for (int k = rng.poisson(p.density * res * p.height * vw); k > 0; --k) {
            const double along = res * (rng.uniform() - 0.5);
            emit(wall_x + (ny[d] != 0 ? along : 0.0), wall_y + (nx[d] != 0 ? along : 0.0), rng.uniform(0.0, p.height), scan);
          }
        }
        // The clutter's sides: points at heights up to the clutter where it stands.
        if (over >= 0.15) {
          for (int k = rng.poisson(p.density * cell_area * 4.0 * v_floor); k > 0; --k) {
            emit(c.x + res * (rng.uniform() - 0.5), c.y + res * (rng.uniform() - 0.5), rng.uniform(0.0, over), scan);
          }
        }
      }
    }
    out.level_truths.push_back(std::move(truth));
  }
  out.scanned_truth = out.level_truths.front();
  // Outliers anywhere in the box.
  const std::size_t outliers = static_cast<std::size_t>(p.outlier_fraction * static_cast<double>(pts.size()));
  const double top = (p.levels - 1) * p.level_gap + ramp_height(base.extent_x_m, base.extent_x_m, p.grade_deg) + p.height;
  for (std::size_t i = 0; i < outliers; ++i) {
    pts.push_back({static_cast<float>(rng.uniform(0.0, base.extent_x_m)), static_cast<float>(rng.uniform(0.0, base.extent_y_m)),
                   static_cast<float>(rng.uniform(-1.0, top + 1.0)), 0.0f});
  }
  // Tilt the whole scan: a real floor is rarely level in the scanner's frame.
  const double ax = p.tilt_x * std::numbers::pi / 180.0, ay = p.tilt_y * std::numbers::pi / 180.0;
  const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay);
  for (CloudPoint& q : pts) {
    const double x = q.x, y = q.y, z = q.z;
    const double y1 = cx * y - sx * z, z1 = sx * y + cx * z;   // about x
    const double x2 = cy * x + sy * z1, z2 = -sy * x + cy * z1;  // about y
    q.x = static_cast<float>(x2), q.y = static_cast<float>(y1), q.z = static_cast<float>(z2);
  }
  return out;
}

}  // namespace drift
