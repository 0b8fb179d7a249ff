#include "engine/smooth/path_complexity.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

constexpr double kLengthRef = 200.0;      // [m]
constexpr double kCurvatureRef = 2.0;     // [rad/m]
constexpr double kFluctuationRef = 0.2;   // [m]
constexpr double kChangesRef = 5.0;       // [1/m]
constexpr double kTrendWindow = 2.0;      // [m]

}  // namespace

void ComplexityWeights::validate() const {
  const double w[4] = {length, curvature, fluctuation, direction_changes};
  double sum = 0.0;
  for (double v : w) {
    if (!std::isfinite(v) || v < 0.0) throw EngineError(ErrorCode::InvalidArgument, "complexity weights must be >= 0");
    sum += v;
  }
  if (std::abs(sum - 1.0) > 1e-9) {
    throw EngineError(ErrorCode::InvalidArgument, "complexity weights must sum to 1, got " + std::to_string(sum));
  }
}

PathComplexity path_complexity(std::span<const Point2> points, const ComplexityWeights& weights) {
  weights.validate();
  PathComplexity c;
  const std::size_t m = points.size();
  if (m < 3) return c;
  std::vector<double> arc(m, 0.0);
  for (std::size_t i = 1; i < m; ++i) {
    arc[i] = arc[i - 1] + std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
  }
  const double length = arc.back();
  double curvature_sum = 0.0;
  int changes = 0;
  for (std::size_t i = 1; i + 1 < m; ++i) {
    const double turn = std::abs(heading_change(points[i - 1], points[i], points[i + 1]));
    const double ds = 0.5 * (arc[i + 1] - arc[i - 1]);
    if (ds > 0.0) curvature_sum += turn / ds;
    if (turn > 1e-9) ++changes;
  }
  // The trend at point i: the chord between the path's points an arc length h before and
  // after it (clamped to the path's ends), so a straight path has no fluctuation at all.
  auto point_at = [&](double a, std::size_t& hint) {
    a = std::clamp(a, 0.0, length);
    while (hint + 1 < m && arc[hint + 1] < a) ++hint;
    while (hint > 0 && arc[hint] > a) --hint;
    const std::size_t j = std::min(hint + 1, m - 1);
    const double seg = arc[j] - arc[hint];
    const double t = seg > 0.0 ? (a - arc[hint]) / seg : 0.0;
    return Point2{points[hint].x + t * (points[j].x - points[hint].x), points[hint].y + t * (points[j].y - points[hint].y)};
  };
  const double h = 0.5 * kTrendWindow;
  double sq = 0.0;
  std::size_t before = 0, after = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const Point2 a = point_at(arc[i] - h, before);
    const Point2 b = point_at(arc[i] + h, after);
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len = std::hypot(dx, dy);
    if (len > 0.0) {
      const double dist = std::abs(dx * (points[i].y - a.y) - dy * (points[i].x - a.x)) / len;
      sq += dist * dist;
    }
  }
  const double rms = std::sqrt(sq / static_cast<double>(m));
  c.length = std::min(1.0, length / kLengthRef);
  c.curvature = std::min(1.0, curvature_sum / static_cast<double>(m - 2) / kCurvatureRef);
  c.fluctuation = std::min(1.0, rms / kFluctuationRef);
  c.direction_changes = length > 0.0 ? std::min(1.0, changes / length / kChangesRef) : 0.0;
  c.score = weights.length * c.length + weights.curvature * c.curvature + weights.fluctuation * c.fluctuation +
            weights.direction_changes * c.direction_changes;
  return c;
}

}  // namespace drift
