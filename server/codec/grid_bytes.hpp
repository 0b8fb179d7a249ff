#pragma once
// A planning map's cells as one byte each, row 0 at the bottom (at the map's origin): the
// body of GET /maps/{id}/grid?format=binary|width and the data of the Foxglove map grids,
// so both say the same thing. Cells: 0 free, 100 occupied, 255 unknown. Width: the roadway
// width W(n) in 5 cm steps (0-254, capped), 255 where the cell is not free.
#include <string>

#include "engine/global/planning_map.hpp"

namespace drift::codec {

enum class GridLayer { Cells, Width };

inline constexpr double kWidthStep = 0.05;  // [m] per step of the width layer

std::string grid_layer_bytes(const PlanningMap& map, GridLayer layer);

// The layer as GET /maps/{id}/grid serves it: "DGRD" (cells) or "DWID" (width), u32 version
// 1, u32 width, u32 height, f64 resolution, f64 origin x, f64 origin y (little-endian), then
// grid_layer_bytes.
std::string grid_layer_message(const PlanningMap& map, GridLayer layer);

}  // namespace drift::codec
