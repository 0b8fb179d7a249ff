#include "server/codec/grid_bytes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace drift::codec {

std::string grid_layer_bytes(const PlanningMap& map, GridLayer layer) {
  const OccupancyGrid& g = map.grid();
  std::string out(g.cells().size(), '\0');
  const RoadwayWidth& width = map.roadway_width();
  for (std::size_t i = 0; i < g.cells().size(); ++i) {
    const CellState s = g.cells()[i];
    if (layer == GridLayer::Width) {
      const Cell c = g.cell_of_index(static_cast<std::int64_t>(i));
      out[i] = static_cast<char>(s == CellState::Free ? std::min(254L, std::lround(width.width_at(c) / kWidthStep)) : 255);
    } else {
      out[i] = static_cast<char>(s == CellState::Free ? 0 : (s == CellState::Occupied ? 100 : 255));
    }
  }
  return out;
}

std::string grid_layer_message(const PlanningMap& map, GridLayer layer) {
  const OccupancyGrid& g = map.grid();
  const std::uint32_t head[3] = {1u, static_cast<std::uint32_t>(g.width()), static_cast<std::uint32_t>(g.height())};
  const double geo[3] = {g.resolution(), g.origin().x, g.origin().y};
  std::string out(4 + sizeof head + sizeof geo, '\0');
  std::memcpy(out.data(), layer == GridLayer::Width ? "DWID" : "DGRD", 4);
  std::memcpy(out.data() + 4, head, sizeof head);
  std::memcpy(out.data() + 16, geo, sizeof geo);
  out += grid_layer_bytes(map, layer);
  return out;
}

}  // namespace drift::codec
