#pragma once
// Each point by its height above the floor beneath it (the local ground of the level being
// imported): floor within floor_band, wall in [wall_min, wall_max] (its top from 1.4 m also
// as a person's head), above the walls (what tells a wall from a person passing), the rest
// (roofs, other levels) left out. Ground too steep to drive counts as wall.
#include <vector>

#include "engine/cloud/ground_map.hpp"
#include "engine/cloud/import_params.hpp"

namespace drift {

struct HeightBands {
  std::vector<ScanPoint> floor, walls;
  std::vector<ScanPoint> head;         // the wall band from a standing person's shoulders up (1.4 m to wall_max)
  std::vector<ScanPoint> above;        // 0.3 m to 1.3 m over the wall band: what a person does not reach
  std::vector<ScanPoint> level_floor;  // floor points on ground near z = 0 (the levelling plane)
  double coverage = 0.0;               // ground patches / patches holding points of this level
};

HeightBands split_by_height(const std::vector<ScanPoint>& points, const GroundMap& ground, const ImportParams& params);

}  // namespace drift
