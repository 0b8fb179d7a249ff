#include "server/codec/grid_bytes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace drift::codec {

std::string grid_layer_bytes(const PlanningMap& map, GridLayer layer) {
  const OccupancyGrid& g = map.grid();
  std::string out(static_cast<std::size_t>(g.cell_count()), '\0');
  const RoadwayWidth& width = map.roadway_width();
  std::vector<CellState> row(static_cast<std::size_t>(g.width()));
  for (int y = 0; y < g.height(); ++y) {
    g.copy_row(y, 0, g.width(), row.data());
    char* to = out.data() + static_cast<std::size_t>(g.index({0, y}));
    for (int x = 0; x < g.width(); ++x) {
      const CellState s = row[static_cast<std::size_t>(x)];
      if (layer == GridLayer::Width) {
        to[x] = static_cast<char>(s == CellState::Free ? std::min(254L, std::lround(width.width_at({x, y}) / kWidthStep)) : 255);
      } else {
        to[x] = static_cast<char>(s == CellState::Free ? 0 : (s == CellState::Occupied ? 100 : 255));
      }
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
