#include "engine/cloud/height_bands.hpp"

#include <cmath>

namespace drift {

namespace {
// A standing person's shoulders [m]: what stands in the roadway lower (a belt conveyor, a
// trolley) is not taken for a person.
constexpr double kHeadHeight = 1.4;
// The band over the walls that no person reaches: from this far over wall_max (a raised
// arm, a helmet, the scanner held high) and this deep [m].
constexpr double kAboveGap = 0.3, kAboveDepth = 1.0;
}  // namespace

HeightBands split_by_height(const std::vector<ScanPoint>& points, const GroundMap& ground, const ImportParams& params) {
  HeightBands b;
  const GroundLevel& chosen = ground.levels[static_cast<std::size_t>(ground.chosen)];
  std::vector<std::uint8_t> holds(ground.z.size(), 0);  // patches holding points of this level
  for (const ScanPoint& q : points) {
    const std::int64_t at = ground.patch_of(q.x, q.y);
    if (at < 0) continue;
    const auto patch = static_cast<std::size_t>(at);
    if (q.z >= chosen.z_min - 2.0 && q.z <= chosen.z_max + 6.0) holds[patch] = 1;
    const float base = ground.z[patch];
    if (std::isnan(base)) continue;
    const double h = q.z - base;
    if (std::abs(h) <= params.floor_band) {
      if (ground.kind[patch] == PatchKind::Steep) {
        for (int k = 0; k < params.min_wall_points; ++k) b.walls.push_back(q);
      } else {
        b.floor.push_back(q);
        if (ground.kind[patch] == PatchKind::Ground && std::abs(q.z) <= params.floor_band) b.level_floor.push_back(q);
      }
    } else if (h >= params.wall_min && h <= params.wall_max) {
      b.walls.push_back(q);
      if (h >= kHeadHeight) b.head.push_back(q);
    } else if (h > params.wall_max + kAboveGap && h <= params.wall_max + kAboveGap + kAboveDepth && !(q.z >= ground.roof[patch])) {
      b.above.push_back(q);
    }
  }
  std::int64_t held = 0, on_ground = 0;
  for (std::size_t i = 0; i < holds.size(); ++i) {
    held += holds[i];
    on_ground += holds[i] && found_floor(ground.kind[i]);
  }
  b.coverage = held ? static_cast<double>(on_ground) / static_cast<double>(held) : 0.0;
  return b;
}

}  // namespace drift
