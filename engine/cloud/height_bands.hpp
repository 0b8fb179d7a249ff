#pragma once
// Each point by its height above the floor beneath it (the local ground of the level being
// imported): floor within floor_band, wall in [wall_min, wall_max], the rest (roofs, other
// levels) left out. Ground too steep to drive counts as wall.
#include <vector>

#include "engine/cloud/ground_map.hpp"
#include "engine/cloud/import_params.hpp"

namespace drift {

struct HeightBands {
  std::vector<ScanPoint> floor, walls;
  std::vector<ScanPoint> level_floor;  // floor points on ground near z = 0 (the levelling plane)
  double coverage = 0.0;               // ground patches / patches holding points of this level
};

HeightBands split_by_height(const std::vector<ScanPoint>& points, const GroundMap& ground, const ImportParams& params);

}  // namespace drift
