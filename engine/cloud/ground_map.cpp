#include "engine/cloud/ground_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kClusterGap = 0.4;  // a vertical gap this large splits a patch's points [m]
constexpr double kLayer = 0.25;      // a cluster's bottom layer, the candidate surface [m]
constexpr int kMinLayerPoints = 3;
constexpr double kHeadroom = 1.5;    // a roof is at least this far over its floor [m]
constexpr double kLevelGap = 7.0;    // floors this far over one another are levels: a roadway's height and rock [m]
constexpr double kMinFloorM2 = 4.0;  // a smaller joined part is not a floor
constexpr double kFillReach = 1.5;   // floor heights are carried this far beside the floor [m]

struct Node {
  std::int64_t patch;
  float z;
  int points;
};

class Parts {
 public:
  explicit Parts(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t{0}); }
  std::size_t find(std::size_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::size_t> parent_;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  auto at = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

}  // namespace

std::int64_t GroundMap::patch_of(double x, double y) const {
  const auto cx = static_cast<std::int64_t>(std::floor((x - origin_x) / cell)), cy = static_cast<std::int64_t>(std::floor((y - origin_y) / cell));
  return cx < 0 || cy < 0 || cx >= width || cy >= height ? -1 : cy * width + cx;
}

GroundMap find_ground(const std::vector<ScanPoint>& points, const GroundParams& p) {
  GroundMap g;
  if (points.empty()) throw EngineError(ErrorCode::InvalidArgument, "no floor found: the cloud is empty");
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const ScanPoint& q : points) x0 = std::min(x0, double{q.x}), y0 = std::min(y0, double{q.y}), x1 = std::max(x1, double{q.x}), y1 = std::max(y1, double{q.y});
  // The patch size: the one asked for, doubled (to at most 2 m) while the patches holding
  // points hold fewer than 20 on average, so a sparse scan still has surfaces to find.
  for (double cell = p.cell;; cell *= 2.0) {
    g.cell = cell;
    g.origin_x = x0 - cell, g.origin_y = y0 - cell;
    const double wx = std::floor((x1 - g.origin_x) / cell) + 2, wy = std::floor((y1 - g.origin_y) / cell) + 2;
    if (wx * wy > static_cast<double>(p.max_patches)) {
      throw EngineError(ErrorCode::TooLarge, "the cloud's ground grid would have " + std::to_string(static_cast<long long>(wx * wy)) +
                                                 " patches of " + std::to_string(cell) + " m, over the limit");
    }
    g.width = static_cast<int>(wx), g.height = static_cast<int>(wy);
    if (2.0 * cell > 2.0 + 1e-9) break;
    std::vector<bool> seen(static_cast<std::size_t>(g.width) * g.height, false);
    std::int64_t held = 0;
    for (const ScanPoint& q : points) {
      const auto i = static_cast<std::size_t>(g.patch_of(q.x, q.y));
      held += !seen[i];
      seen[i] = true;
    }
    if (static_cast<double>(points.size()) >= 20.0 * static_cast<double>(held)) break;
  }
  const double cell_m = g.cell;
  const std::int64_t patches = static_cast<std::int64_t>(g.width) * g.height;
  auto patch_of = [&](const ScanPoint& q) { return g.patch_of(q.x, q.y); };

  // Each patch's heights, sorted: a counting sort by patch, then a sort within each.
  std::vector<std::uint32_t> start(static_cast<std::size_t>(patches) + 1, 0);
  for (const ScanPoint& q : points) ++start[static_cast<std::size_t>(patch_of(q)) + 1];
  for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<float> zs(points.size());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const ScanPoint& q : points) zs[fill[static_cast<std::size_t>(patch_of(q))]++] = q.z;
  }
  // Candidate surfaces: the bottom layer of each vertical cluster.
  std::vector<Node> nodes;
  std::vector<std::uint32_t> first(static_cast<std::size_t>(patches) + 1, 0);
  for (std::int64_t c = 0; c < patches; ++c) {
    first[static_cast<std::size_t>(c)] = static_cast<std::uint32_t>(nodes.size());
    const auto b = zs.begin() + start[static_cast<std::size_t>(c)], e = zs.begin() + start[static_cast<std::size_t>(c) + 1];
    if (b == e) continue;
    ++g.footprint_patches;
    std::sort(b, e);
    for (auto k = b; k != e;) {
      auto end = k + 1;
      while (end != e && *end - *(end - 1) <= kClusterGap) ++end;
      auto top = k;
      while (top != end && *top <= *k + kLayer) ++top;
      auto next = top;
      while (next != end && *next <= *k + 2 * kLayer) ++next;
      // A surface: its layer holds at least twice the points of the layer above it (not
      // the middle of a wall or of strewn points).
      if (top - k >= kMinLayerPoints && top - k >= 2 * (next - top)) nodes.push_back({c, *(k + (top - k) / 2), static_cast<int>(top - k)});
      k = end;
    }
  }
  first[static_cast<std::size_t>(patches)] = static_cast<std::uint32_t>(nodes.size());

  // Join candidates of neighbouring patches within the slope and step limits: the most two
  // patches dx, dy apart may differ in height and be one floor the robot drives.
  const double rise = std::tan(p.max_slope_deg * kDegree);
  auto step_limit = [&](int dx, int dy) { return rise * cell_m * std::hypot(dx, dy) + p.max_step; };
  Parts parts(nodes.size());
  const int dxs[4] = {1, 0, 1, -1}, dys[4] = {0, 1, 1, 1};
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const std::int64_t cx = nodes[a].patch % g.width, cy = nodes[a].patch / g.width;
    for (int d = 0; d < 4; ++d) {
      const std::int64_t nx = cx + dxs[d], ny = cy + dys[d];
      if (nx < 0 || nx >= g.width || ny >= g.height) continue;
      const std::int64_t n = ny * g.width + nx;
      const double limit = step_limit(dxs[d], dys[d]);
      for (std::uint32_t b = first[static_cast<std::size_t>(n)]; b < first[static_cast<std::size_t>(n) + 1]; ++b) {
        if (std::abs(nodes[a].z - nodes[b].z) <= limit) parts.join(a, b);
      }
    }
  }
  // Floors and roofs alternate up each patch's stack of surfaces: floor, its roof, the
  // floor of a level above, its roof. A joined part is a floor when more of its surfaces
  // stand at floor places in their stacks than at roof places. (Small parts, the tops of
  // things standing on the floor, are left out of the stacks.)
  std::vector<std::size_t> part(nodes.size());
  std::vector<std::int64_t> size(nodes.size(), 0), floor_votes(nodes.size(), 0);
  for (std::size_t a = 0; a < nodes.size(); ++a) ++size[part[a] = parts.find(a)];
  const auto min_nodes = static_cast<std::int64_t>(kMinFloorM2 / (cell_m * cell_m));
  for (std::int64_t c = 0; c < patches; ++c) {
    int place = 0;
    float last = -std::numeric_limits<float>::infinity();
    for (std::uint32_t a = first[static_cast<std::size_t>(c)]; a < first[static_cast<std::size_t>(c) + 1]; ++a) {
      if (size[part[a]] < min_nodes) continue;
      if (nodes[a].z - last < kHeadroom) continue;  // the same surface, a little higher
      floor_votes[part[a]] += place % 2 == 0 ? 1 : -1;
      last = nodes[a].z;
      ++place;
    }
  }
  std::vector<bool> floor_part(nodes.size(), false);
  bool any = false;
  for (std::size_t r = 0; r < nodes.size(); ++r) {
    floor_part[r] = size[r] >= min_nodes && floor_votes[r] > 0;
    any = any || floor_part[r];
  }
  if (!any) throw EngineError(ErrorCode::InvalidArgument, "no floor found: no near-level surface of 4 m^2 or more under open space");

  // Levels: where one patch holds two floors a roadway's height apart, cut between them.
  std::vector<double> cuts;
  for (std::int64_t c = 0; c < patches; ++c) {
    float last = std::numeric_limits<float>::quiet_NaN();
    for (std::uint32_t a = first[static_cast<std::size_t>(c)]; a < first[static_cast<std::size_t>(c) + 1]; ++a) {
      if (!floor_part[part[a]]) continue;
      if (!std::isnan(last) && nodes[a].z - last >= kLevelGap) cuts.push_back(0.5 * (last + nodes[a].z));
      last = nodes[a].z;
    }
  }
  std::vector<double> level_cuts;  // the medians of the cut heights, clustered
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t i = 0; i < cuts.size();) {
    std::size_t j = i + 1;
    while (j < cuts.size() && cuts[j] - cuts[j - 1] <= kHeadroom) ++j;
    // A few stray pairs are noise, not a level: a level overlaps another over 8 m^2 at least.
    if (static_cast<double>(j - i) * cell_m * cell_m >= 8.0) level_cuts.push_back(cuts[i + (j - i) / 2]);
    i = j;
  }
  auto level_of = [&](float z) {
    return static_cast<int>(std::upper_bound(level_cuts.begin(), level_cuts.end(), static_cast<double>(z)) - level_cuts.begin());
  };
  g.levels.assign(level_cuts.size() + 1, GroundLevel{0.0, 1e300, -1e300});
  std::vector<std::int64_t> level_patches(g.levels.size(), 0);
  for (std::int64_t c = 0; c < patches; ++c) {
    int last_level = -1;
    for (std::uint32_t a = first[static_cast<std::size_t>(c)]; a < first[static_cast<std::size_t>(c) + 1]; ++a) {
      if (!floor_part[part[a]]) continue;
      const int l = level_of(nodes[a].z);
      GroundLevel& lv = g.levels[static_cast<std::size_t>(l)];
      lv.z_min = std::min(lv.z_min, double{nodes[a].z}), lv.z_max = std::max(lv.z_max, double{nodes[a].z});
      if (l != last_level) ++level_patches[static_cast<std::size_t>(l)];
      last_level = l;
    }
  }
  for (std::size_t l = 0; l < g.levels.size(); ++l) g.levels[l].floor_m2 = static_cast<double>(level_patches[l]) * cell_m * cell_m;
  if (p.level >= 0) {
    if (p.level >= static_cast<int>(g.levels.size())) {
      throw EngineError(ErrorCode::InvalidArgument, "level " + std::to_string(p.level) + " was asked for; the cloud has " +
                                                        std::to_string(g.levels.size()) + " (0 the lowest)");
    }
    g.chosen = p.level;
  } else {
    g.chosen = static_cast<int>(std::max_element(level_patches.begin(), level_patches.end()) - level_patches.begin());
  }

  // The chosen level's height map: in a patch with two candidates of that level, the
  // lowest (the floor under a roof that was taken for floor where its own floor is missing).
  g.z.assign(static_cast<std::size_t>(patches), std::numeric_limits<float>::quiet_NaN());
  g.kind.assign(static_cast<std::size_t>(patches), PatchKind::None);
  std::vector<int> best(static_cast<std::size_t>(patches), 0);
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    if (!floor_part[part[a]] || level_of(nodes[a].z) != g.chosen) continue;
    const auto c = static_cast<std::size_t>(nodes[a].patch);
    if (best[c] == 0) {
      best[c] = nodes[a].points;
      g.z[c] = nodes[a].z;
      g.kind[c] = PatchKind::Ground;
    }
  }
  // Steps: a patch higher than one beside it by more than the joins allow is a step's top
  // (a ledge the robot must not drive off or climb, or the top of something standing on the
  // floor, joined where its own floor was hidden): an obstacle, and no slope of the floor, so
  // it is left out of the grades. Two floors side by side that never joined each count as
  // floor, so the joins alone do not keep a ledge out.
  std::vector<std::uint8_t> step_top(g.kind.size(), 0);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
      if (g.kind[i] != PatchKind::Ground) continue;
      for (int dy = -1; dy <= 1 && !step_top[i]; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= g.width || ny >= g.height) continue;
          const std::size_t j = static_cast<std::size_t>(ny) * g.width + nx;
          if (g.kind[j] == PatchKind::Ground && g.z[i] - g.z[j] > step_limit(dx, dy)) {
            step_top[i] = 1;
            break;
          }
        }
      }
    }
  }
  // Grades, and the patches too steep to drive: a least-squares plane through the floor's
  // heights within two patches, step tops left out (central differences of single patches
  // were seen to read a 5 degree real ramp as 10, from each patch's few centimetres of noise).
  std::vector<double> grades;
  std::vector<std::uint8_t> steep(g.kind.size(), 0);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
      if (g.kind[i] != PatchKind::Ground) continue;
      if (step_top[i]) {
        steep[i] = 1;
        continue;
      }
      double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, sxy = 0, sxz = 0, syz = 0;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= g.width || ny >= g.height) continue;
          const std::size_t j = static_cast<std::size_t>(ny) * g.width + nx;
          if (g.kind[j] != PatchKind::Ground || step_top[j]) continue;
          const double px = dx * cell_m, py = dy * cell_m, pz = g.z[j];
          n += 1, sx += px, sy += py, sz += pz, sxx += px * px, syy += py * py, sxy += px * py, sxz += px * pz, syz += py * pz;
        }
      }
      if (n < 8) continue;
      // Centred normal equations for z = a + b x + c y.
      const double cxx = sxx - sx * sx / n, cyy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
      const double cxz = sxz - sx * sz / n, cyz = syz - sy * sz / n;
      const double det = cxx * cyy - cxy * cxy;
      if (det <= 1e-12) continue;
      const double gx = (cxz * cyy - cyz * cxy) / det, gy = (cyz * cxx - cxz * cxy) / det;
      const double grade = std::atan(std::hypot(gx, gy)) / kDegree;
      grades.push_back(grade);
      steep[i] = grade > p.max_slope_deg;
    }
  }
  for (std::size_t i = 0; i < steep.size(); ++i) {
    if (steep[i]) {
      g.kind[i] = PatchKind::Steep;
      ++g.steep_patches;
    }
  }
  g.grade_p50_deg = percentile(grades, 0.5);
  g.grade_p95_deg = percentile(grades, 0.95);
  g.grade_max_deg = grades.empty() ? 0.0 : *std::max_element(grades.begin(), grades.end());
  for (PatchKind k : g.kind) g.ground_patches += found_floor(k);
  // Carry the floor's height beside it, under the walls and what stands on the floor.
  const int passes = static_cast<int>(std::ceil(kFillReach / cell_m));
  std::vector<float> next;
  for (int pass = 0; pass < passes; ++pass) {
    next = g.z;
    bool grew = false;
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
        if (!std::isnan(g.z[i])) continue;
        double sum = 0.0;
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= g.width || ny >= g.height) continue;
            const float v = g.z[static_cast<std::size_t>(ny) * g.width + nx];
            if (!std::isnan(v)) sum += v, ++n;
          }
        }
        if (n > 0) {
          next[i] = static_cast<float>(sum / n);
          g.kind[i] = PatchKind::Filled;
          grew = true;
        }
      }
    }
    g.z.swap(next);
    if (!grew) break;
  }
  // What lies over the floor clear of what stands on it: the lowest point a headroom or more
  // over the floor with a gap that splits clusters (kClusterGap) below it. From there up is the
  // roof, or what hangs from it, not something standing on the floor.
  g.roof.assign(static_cast<std::size_t>(patches), std::numeric_limits<float>::quiet_NaN());
  for (std::int64_t c = 0; c < patches; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (std::isnan(g.z[i])) continue;
    const auto b = zs.begin() + start[i], e = zs.begin() + start[i + 1];
    for (auto k = std::lower_bound(b, e, static_cast<float>(g.z[i] + kHeadroom)); k != e && k != b; ++k) {
      if (*k - *(k - 1) >= kClusterGap) {
        g.roof[i] = *k;
        break;
      }
    }
  }
  return g;
}

GroundPreview preview_of(const GroundMap& g) {
  GroundPreview p;
  const int f = std::max(1, (std::max(g.width, g.height) + 159) / 160);
  p.cell = g.cell * f;
  p.origin[0] = g.origin_x, p.origin[1] = g.origin_y;
  p.width = (g.width + f - 1) / f, p.height = (g.height + f - 1) / f;
  p.z.assign(static_cast<std::size_t>(p.width) * p.height, std::numeric_limits<float>::quiet_NaN());
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      double sum = 0;
      int n = 0;
      for (int dy = 0; dy < f; ++dy) {
        for (int dx = 0; dx < f; ++dx) {
          const int gx = x * f + dx, gy = y * f + dy;
          if (gx >= g.width || gy >= g.height) continue;
          const std::size_t i = static_cast<std::size_t>(gy) * g.width + gx;
          if (found_floor(g.kind[i])) sum += g.z[i], ++n;
        }
      }
      if (n > 0) p.z[static_cast<std::size_t>(y) * p.width + x] = static_cast<float>(sum / n);
    }
  }
  return p;
}

}  // namespace drift
