#include "engine/smooth/adaptive_smoother.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "engine/core/engine_error.hpp"
#include "engine/smooth/spline_fit.hpp"

namespace drift {

// Nearest-point queries against the raw points, exact within `reach`: a hash grid of
// buckets `reach` wide, so only the 3 x 3 buckets around a query can hold a closer point.
class NearestPoint {
 public:
  NearestPoint(std::span<const Point2> points, double reach) : points_(points), reach_(reach) {
    for (std::size_t i = 0; i < points.size(); ++i) buckets_[key(bucket(points[i].x), bucket(points[i].y))].push_back(i);
  }
  // The distance to the nearest point, or +infinity when none is within reach; `index`
  // receives that point's index.
  double distance(Point2 q) const {
    std::size_t index = 0;
    return distance(q, index);
  }
  double distance(Point2 q, std::size_t& index) const {
    double best = std::numeric_limits<double>::infinity();  // squared
    const long bx = bucket(q.x), by = bucket(q.y);
    for (long dy = -1; dy <= 1; ++dy) {
      for (long dx = -1; dx <= 1; ++dx) {
        const auto it = buckets_.find(key(bx + dx, by + dy));
        if (it == buckets_.end()) continue;
        for (std::size_t i : it->second) {
          const double ex = points_[i].x - q.x, ey = points_[i].y - q.y;
          if (ex * ex + ey * ey < best) {
            best = ex * ex + ey * ey;
            index = i;
          }
        }
      }
    }
    return best <= reach_ * reach_ ? std::sqrt(best) : std::numeric_limits<double>::infinity();
  }

 private:
  long bucket(double v) const { return static_cast<long>(std::floor(v / reach_)); }
  static long long key(long x, long y) { return (static_cast<long long>(x) << 32) ^ static_cast<long long>(y & 0xffffffff); }
  std::span<const Point2> points_;
  double reach_;
  std::unordered_map<long long, std::vector<std::size_t>> buckets_;
};

namespace {

constexpr double kRepairWeightFactor = 4.0;
constexpr double kMaxWeight = 1e4;
constexpr int kRepairWindow = 8;  // raw points either side of a collision that get weight

struct Candidate {
  std::vector<Point2> points;
  std::vector<double> params;  // curve parameter of each point
};

Candidate sample(const BSpline& curve, double length, double spacing) {
  Candidate c;
  const int count = std::max(2, static_cast<int>(std::ceil(length / spacing)) + 1);
  c.points.reserve(count);
  c.params.reserve(count);
  int span = -1;
  for (int i = 0; i < count; ++i) {
    const double u = static_cast<double>(i) / (count - 1);
    c.params.push_back(u);
    c.points.push_back(curve.evaluate(u, span));
  }
  return c;
}

// The signed curvature at each of the candidate's points: for the one accepted only, as
// most candidates of a long route are refitted.
std::vector<double> curvature(const BSpline& curve, const std::vector<double>& params) {
  const BSpline d1 = curve.derivative();
  const BSpline d2 = d1.derivative();
  std::vector<double> k;
  k.reserve(params.size());
  int s1 = -1, s2 = -1;
  for (const double u : params) {
    const Point2 a = d1.evaluate(u, s1), b = d2.evaluate(u, s2);
    const double speed = std::sqrt(a.x * a.x + a.y * a.y);
    k.push_back(speed > 1e-12 ? (a.x * b.y - a.y * b.x) / (speed * speed * speed) : 0.0);
  }
  return k;
}

std::vector<Point2> without_duplicates(std::span<const Point2> raw) {
  std::vector<Point2> out;
  out.reserve(raw.size());
  for (const Point2& p : raw) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw EngineError(ErrorCode::InvalidArgument, "path points must be finite numbers");
    }
    if (out.empty() || !(p == out.back())) out.push_back(p);
  }
  return out;
}

}  // namespace

const char* to_string(SmoothingBranch b) {
  switch (b) {
    case SmoothingBranch::Unchanged: return "unchanged";
    case SmoothingBranch::Accepted: return "accepted";
    case SmoothingBranch::ReducedS: return "reduced_s";
    case SmoothingBranch::Repaired: return "repaired";
    case SmoothingBranch::FellBack: return "fell_back";
  }
  return "unchanged";
}

AdaptiveSmoother::AdaptiveSmoother(const FootprintChecker& checker, const DistanceField& clearance, double margin)
    : checker_(&checker), clearance_(&clearance), margin_(margin) {
  if (!std::isfinite(margin) || margin < 0.0) {
    throw EngineError(ErrorCode::InvalidArgument, "the clearance margin must be a finite number >= 0");
  }
}

std::vector<double> AdaptiveSmoother::collisions(const std::vector<Point2>& points, const std::vector<double>& params,
                                                 double spacing, const NearestPoint& nearest,
                                                 const std::vector<double>& raw_gap) const {
  const Footprint& fp = checker_->footprint();
  const double r = fp.circumscribed_radius();
  const std::size_t n = points.size();
  std::vector<double> heading(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Point2 a = points[j > 0 ? j - 1 : j], b = points[j + 1 < n ? j + 1 : j];
    heading[j] = std::atan2(b.y - a.y, b.x - a.x);
  }
  // The raw route's narrowest gap: where the margin and the sweep stay below it, which raw
  // point is nearest does not matter, and it is not looked for.
  const double narrowest = raw_gap.empty() ? 0.0 : *std::min_element(raw_gap.begin(), raw_gap.end());
  std::vector<double> hits;
  // The ends are the raw route's, which the planner accepted; between them the body is
  // checked at every output point and halfway to the next. Every point of the body moves at
  // most (spacing + R_c |turn|) from one output point to the next, so each pose in between
  // lies within a quarter of that of a checked one: that is the extra margin. A circle does
  // not turn, and its centre's chord dips at most sqrt(R^2 + (spacing / 2)^2) - R.
  auto check = [&](Point2 at, double h, double turn, double u) {
    const double extra = fp.is_circle()
                             ? std::sqrt((r + margin_) * (r + margin_) + 0.0625 * spacing * spacing) - r - margin_
                             : 0.25 * (spacing + r * turn);
    // Never asked to be clearer than the raw route is where it runs nearest (a start or goal
    // in a tight spot), nor clearer than the margin and the sweep.
    double wanted = margin_ + extra;
    if (wanted > narrowest - 2.0 * kClearanceTolerance) {
      std::size_t near = 0;
      nearest.distance(at, near);
      wanted = std::max(0.0, std::min(wanted, raw_gap[near] - 2.0 * kClearanceTolerance));
    }
    if (!checker_->fits({at.x, at.y, h}, wanted)) hits.push_back(u);
  };
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const double change = std::remainder(heading[j + 1] - heading[j], 2.0 * std::numbers::pi);
    const double turn = std::abs(change);
    if (j > 0) check(points[j], heading[j], turn, params[j]);
    const Point2 mid{0.5 * (points[j].x + points[j + 1].x), 0.5 * (points[j].y + points[j + 1].y)};
    check(mid, heading[j] + 0.5 * change, turn, 0.5 * (params[j] + params[j + 1]));
  }
  return hits;
}

SmoothedPath AdaptiveSmoother::smooth(std::span<const Point2> raw_in, const SmoothingParams& params,
                                      SmoothingObserver* observer) const {
  params.validate();
  SmoothedPath out;
  SmoothingReport& report = out.report;
  const std::vector<Point2> raw = without_duplicates(raw_in);
  if (observer) observer->on_raw(raw);
  auto give_raw = [&](SmoothingBranch branch) {
    report.branch = branch;
    report.degree = 0;
    report.s = 0.0;
    report.max_deviation_m = 0.0;
    report.residual = 0.0;
    report.curvature.assign(raw.size(), 0.0);
    out.points = raw;
    if (observer) observer->on_result(out.points, false);
    return out;
  };
  const int m = static_cast<int>(raw.size());
  if (m <= 4 || params.mode == SmoothingMode::Off) return give_raw(SmoothingBranch::Unchanged);

  const OccupancyGrid& grid = checker_->grid();
  const double res = grid.resolution();
  report.complexity = path_complexity(raw, params.weights);
  const double score = report.complexity.score;
  int degree = params.manual_degree;
  double s = params.manual_s;
  if (params.mode == SmoothingMode::Auto) {
    degree = score < 1.0 / 3.0 ? 3 : (score < 2.0 / 3.0 ? 4 : 5);
    const double sigma = res * (0.5 + 2.5 * score);
    s = m * sigma * sigma;
  }
  degree = std::min(degree, m - 1);
  report.initial_s = s;

  double d_max = params.max_deviation_m;
  if (d_max <= 0.0) {
    // The DistanceField less half a cell diagonal bounds each point's clearance from below;
    // the spare room is what the body's half width (its inscribed radius) and margin leave.
    const double body = checker_->footprint().inscribed_radius() + margin_;
    std::vector<double> spare;
    spare.reserve(raw.size());
    for (const Point2& p : raw) {
      const std::optional<Cell> cell = grid.cell_at(p);
      const double c = cell ? clearance_->at(*cell) - res * std::sqrt(0.5) : 0.0;
      spare.push_back(c - body);
    }
    std::nth_element(spare.begin(), spare.begin() + spare.size() / 2, spare.end());
    d_max = std::clamp(0.5 * spare[spare.size() / 2], res, 1.0);
  }
  report.d_max_m = d_max;
  const double spacing = params.sample_spacing_m > 0.0 ? params.sample_spacing_m : res;
  double length = 0.0;
  for (int i = 1; i < m; ++i) {
    length += std::sqrt((raw[i].x - raw[i - 1].x) * (raw[i].x - raw[i - 1].x) + (raw[i].y - raw[i - 1].y) * (raw[i].y - raw[i - 1].y));
  }
  const NearestPoint nearest(raw, d_max);
  // The raw route's own gap at each point, facing along it (capped where it does not matter).
  std::vector<double> raw_gap(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const Point2 a = raw[i > 0 ? i - 1 : i], b = raw[i + 1 < raw.size() ? i + 1 : i];
    raw_gap[i] = checker_->gap({raw[i].x, raw[i].y, std::atan2(b.y - a.y, b.x - a.x)}, margin_ + 1.0);
  }

  std::vector<double> weights(static_cast<std::size_t>(m), 1.0);
  SmoothingBranch branch = SmoothingBranch::Accepted;
  double rho_hint = 0.0;
  for (int attempt = 0; attempt < params.max_refits; ++attempt) {
    const SplineFit fit = fit_smoothing_spline(raw, degree, s, weights, rho_hint);
    if (fit.rho > 0.0) rho_hint = fit.rho;
    ++report.fits;
    Candidate c = sample(fit.curve, length, spacing);
    // Each point's distance from the raw route: within d_max of it, and the deviation.
    std::vector<double> apart(c.points.size());
    bool within = true;
    for (std::size_t j = 0; j < c.points.size() && within; ++j) within = std::isfinite(apart[j] = nearest.distance(c.points[j]));
    // Parameters where the oriented footprint breaks the clearance rule.
    const std::vector<double> hits =
        within ? collisions(c.points, c.params, spacing, nearest, raw_gap) : std::vector<double>{};
    if (observer) observer->on_candidate(c.points, degree, s, within, within && hits.empty());
    if (!within) {
      if (branch == SmoothingBranch::Accepted) branch = SmoothingBranch::ReducedS;
      s = s > 1e-9 ? 0.5 * s : 0.0;
      continue;
    }
    if (!hits.empty()) {
      ++report.collisions;
      branch = SmoothingBranch::Repaired;
      // Pull the curve to the raw points around each collision.
      for (double u : hits) {
        const auto it = std::lower_bound(fit.params.begin(), fit.params.end(), u);
        const int centre = static_cast<int>(it - fit.params.begin());
        for (int i = std::max(0, centre - kRepairWindow); i <= std::min(m - 1, centre + kRepairWindow); ++i) {
          weights[i] = std::min(kMaxWeight, weights[i] * kRepairWeightFactor);
        }
      }
      s *= 0.7;
      continue;
    }
    const double deviation = apart.empty() ? 0.0 : *std::max_element(apart.begin(), apart.end());
    report.branch = branch;
    report.degree = degree;
    report.s = s;
    report.max_deviation_m = deviation;
    report.residual = fit.residual;
    report.curvature = curvature(fit.curve, c.params);
    out.points = std::move(c.points);
    if (observer) observer->on_result(out.points, true);
    return out;
  }
  return give_raw(SmoothingBranch::FellBack);
}

}  // namespace drift
