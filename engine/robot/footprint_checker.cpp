#include "engine/robot/footprint_checker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/grid/point_clearance.hpp"

namespace drift {

FootprintChecker::FootprintChecker(const OccupancyGrid& grid, const DistanceField& clearance, const Footprint& footprint)
    : grid_(&grid),
      clearance_(&clearance),
      footprint_(footprint),
      inner_(footprint.inscribed_radius()),
      outer_(footprint.circumscribed_radius()),
      inv_res_(1.0 / grid.resolution()),
      reach_(outer_ + std::numbers::sqrt2 * grid.resolution()) {
  if (footprint.is_circle()) return;
  double x0 = 1e18, x1 = -1e18, y0 = 1e18, y1 = -1e18;
  for (const Point2& v : footprint.body().vertices()) {
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  }
  // Cut the longer side into pieces half as long as the short side; each piece's circumscribed disc.
  const bool along_x = x1 - x0 >= y1 - y0;
  const double long_side = along_x ? x1 - x0 : y1 - y0, short_side = along_x ? y1 - y0 : x1 - x0;
  const int n = std::max(1, static_cast<int>(std::ceil(2.0 * long_side / short_side - 1e-9)));
  const double piece = long_side / n;
  for (int i = 0; i < n; ++i) {
    const double a = (along_x ? x0 : y0) + (i + 0.5) * piece, b = 0.5 * (along_x ? y0 + y1 : x0 + x1);
    discs_.push_back({along_x ? Point2{a, b} : Point2{b, a}, 0.5 * std::hypot(piece, short_side)});
  }
}

double FootprintChecker::point_lower_bound(Point2 p, double radius) const {
  const OccupancyGrid& g = *grid_;
  const double gx = (p.x - g.origin().x) * inv_res_, gy = (p.y - g.origin().y) * inv_res_;
  if (!(gx >= 0.0 && gy >= 0.0 && gx < g.width() && gy < g.height())) return 0.0;
  const Cell c{static_cast<int>(gx), static_cast<int>(gy)};
  if (g.at(c) != CellState::Free) return 0.0;
  const double ox = gx - c.x - 0.5, oy = gy - c.y - 0.5;
  return clearance_->at(c) - std::sqrt(ox * ox + oy * oy) * g.resolution() - std::numbers::sqrt2 * 0.5 * g.resolution() -
         radius;
}

double FootprintChecker::decided_by_field(Pose2 pose, double enough, double c_t, double s_t, bool& decided) const {
  decided = true;
  const OccupancyGrid& g = *grid_;
  const Point2 p{pose.x, pose.y};
  const std::optional<Cell> on = g.cell_at(p);
  if (!on || g.at(*on) != CellState::Free) return 0.0;
  const Cell c = *on;
  if (gap_lower_bound(pose) >= enough) return enough;
  // The covering discs bound the gap from below more tightly.
  double discs = enough;
  for (const Disc& d : discs_) {
    const Point2 at{pose.x + c_t * d.centre.x - s_t * d.centre.y, pose.y + s_t * d.centre.x + c_t * d.centre.y};
    discs = std::min(discs, point_lower_bound(at, d.radius));
    if (discs < enough) break;
  }
  if (discs >= enough) return enough;
  // The nearest obstacle centre is at most D + |p - centre| away, so the gap is at most
  // that less the inscribed radius: within it the footprint certainly meets it.
  const Point2 centre = g.centre_of(c);
  const double upper = clearance_->at(c) + std::hypot(p.x - centre.x, p.y - centre.y) - inner_;
  if (upper < -1e-9) return 0.0;
  decided = false;
  return std::max(0.0, upper) + 1e-9;  // the most the exact test has to look for
}

double FootprintChecker::gap(Pose2 pose, double enough) const {
  if (footprint_.is_circle()) {
    const Point2 p{pose.x, pose.y};
    return std::max(0.0, clearance_at(*grid_, *clearance_, p, enough + outer_) - outer_);
  }
  bool decided = false;
  const double bound = decided_by_field(pose, enough, std::cos(pose.theta), std::sin(pose.theta), decided);
  return decided ? bound : polygon_gap(pose, std::min(enough, bound));
}

bool FootprintChecker::fits(Pose2 pose, double margin, double c_t, double s_t) const {
  // A gap within the tolerance of the margin is a tie, and a tie does not fit: the heading
  // masks decide the same way, whatever rounding each computation takes.
  const double limit = margin + kClearanceTolerance;
  if (footprint_.is_circle()) return gap(pose, limit + kClearanceTolerance) > limit;
  bool decided = false;
  const double bound = decided_by_field(pose, limit + kClearanceTolerance, c_t, s_t, decided);
  if (decided) return bound > limit;
  if (bound <= limit) return false;  // the gap is at most the bound
  return polygon_fits(pose, limit, c_t, s_t);
}

bool FootprintChecker::polygon_fits(Pose2 pose, double margin, double c_t, double s_t) const {
  const OccupancyGrid& g = *grid_;
  const ConvexPolygon poly = posed(footprint_.body(), {pose.x, pose.y}, c_t, s_t);
  const double res = g.resolution();
  const Point2 o = g.origin();
  const double x_end = o.x + g.width() * res, y_end = o.y + g.height() * res;
  double bx0 = poly.v[0].x, bx1 = bx0, by0 = poly.v[0].y, by1 = by0;
  for (const Point2& v : poly.vertices()) {
    // The map edge is a wall.
    if (std::min(std::min(v.x - o.x, v.y - o.y), std::min(x_end - v.x, y_end - v.y)) <= margin) return false;
    bx0 = std::min(bx0, v.x), bx1 = std::max(bx1, v.x), by0 = std::min(by0, v.y), by1 = std::max(by1, v.y);
  }
  const OccupancyGrid::CellBox box = g.cells_within({bx0 - margin, by0 - margin}, {bx1 + margin, by1 + margin});
  const double half_diagonal = std::numbers::sqrt2 * 0.5 * res;
  // The cell's centre in the body frame decides most cells: within the margin, the square
  // is; farther than the margin and half its diagonal, it is not.
  auto meets = [&](int x, int y) {
    const double dx = o.x + (x + 0.5) * res - pose.x, dy = o.y + (y + 0.5) * res - pose.y;
    const double d = footprint_.distance_to({c_t * dx + s_t * dy, -s_t * dx + c_t * dy});
    return d <= margin || (d <= margin + half_diagonal && square_within(poly, o.x + x * res, o.y + y * res, res, margin));
  };
  return !g.find_not_free(box, meets);
}

double FootprintChecker::polygon_gap(Pose2 pose, double enough) const {
  const OccupancyGrid& g = *grid_;
  const ConvexPolygon poly = posed(footprint_.body(), pose);
  const double res = g.resolution();
  const Point2 o = g.origin();
  const double x_end = o.x + g.width() * res, y_end = o.y + g.height() * res;
  // The map edge is a wall.
  double best = enough;
  for (const Point2& v : poly.vertices()) {
    best = std::min({best, v.x - o.x, v.y - o.y, x_end - v.x, y_end - v.y});
  }
  if (best <= 0.0) return 0.0;
  // Only cells within `best` of the posed polygon's bounding box can come nearer.
  double bx0 = poly.v[0].x, bx1 = bx0, by0 = poly.v[0].y, by1 = by0;
  for (const Point2& v : poly.vertices()) {
    bx0 = std::min(bx0, v.x), bx1 = std::max(bx1, v.x), by0 = std::min(by0, v.y), by1 = std::max(by1, v.y);
  }
  const OccupancyGrid::CellBox box = g.cells_within({bx0 - best, by0 - best}, {bx1 + best, by1 + best});
  const double skip = outer_ + best + std::numbers::sqrt2 * 0.5 * res;
  const bool touches = g.find_not_free(box, [&](int x, int y) {
    const double x0 = o.x + x * res, y0 = o.y + y * res;
    // A square whose centre lies beyond the circumscribed circle plus the best gap so far
    // cannot come nearer.
    const double dx = x0 + 0.5 * res - pose.x, dy = y0 + 0.5 * res - pose.y;
    if (dx * dx + dy * dy > skip * skip) return false;
    best = std::min(best, distance_to_square(poly, x0, y0, res));
    return best <= 0.0;
  });
  return touches ? 0.0 : best;
}

bool FootprintChecker::fits_some_heading(Point2 p, double margin, int headings) const {
  for (int k = 0; k < headings; ++k) {
    if (fits({p.x, p.y, 2.0 * std::numbers::pi * k / headings}, margin)) return true;
  }
  return false;
}

}  // namespace drift
