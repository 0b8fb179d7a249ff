#pragma once
// A whole mine level, as a layout (roadway_layout.hpp): main haulage drifts across it,
// room-and-pillar panels between them (entries parallel to the mains, crosscuts every
// 20-50 m from main to main through every entry), barrier pillars between panels with a
// ventilation connection through each, sublevel drifts off the outer sides of the mains
// (dead ends every 20-50 m), a ramp in switchbacks from a main to the level's edge, and
// ventilation drifts from the mains' far ends to a shaft. Its size is set by the caller.
// Deterministic: the same parameters give the same level on every platform.
#include <cstdint>

#include "engine/grid/roadway_layout.hpp"

namespace drift {

struct MineLevelParams {
  double extent_x_m = 1000.0;
  double extent_y_m = 500.0;
  double haulage_width_m = 5.5;
  double panel_width_m = 4.0;        // entries, crosscuts and sublevel drifts
  double ventilation_width_m = 3.0;
  double ramp_width_m = 5.0;
  std::uint64_t seed = 1;
  void validate() const;  // throws EngineError(InvalidArgument): at least 200 m x 100 m
};

RoadwayLayout generate_mine_level(const MineLevelParams& params);

}  // namespace drift
