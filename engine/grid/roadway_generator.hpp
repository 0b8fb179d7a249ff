#pragma once
// Synthetic underground roadway networks like a mine working face (paper Fig. 3-4): main
// roadways across the area, crosscuts joining them (junctions and loops), and dead-end
// drifts with turns; widths between 3 and 6 m, about 4 m on average.
// Deterministic: the same parameters and seed give the same layout on every platform.
#include <cstdint>

#include "engine/grid/roadway_layout.hpp"

namespace drift {

struct RoadwayGeneratorParams {
  double extent_x_m = 60.0;   // map size [m]
  double extent_y_m = 40.0;
  double min_width_m = 3.0;   // roadway width range [m]
  double mean_width_m = 4.0;
  double max_width_m = 6.0;
  double pillar_m = 6.0;      // least rock between two roadways that do not meet [m]
  double branch_density = 1.0 / 500.0;  // dead-end drifts per square metre of map [1/m^2]
  std::uint64_t seed = 1;
  void validate() const;  // throws EngineError(InvalidArgument)
};

RoadwayLayout generate_roadway_layout(const RoadwayGeneratorParams& params);

}  // namespace drift
