#include "server/codec/grid_bytes.hpp"

#include <algorithm>
#include <cmath>

namespace drift::codec {

std::string grid_layer_bytes(const PlanningMap& map, GridLayer layer) {
  const OccupancyGrid& g = map.grid();
  std::string out(g.cells().size(), '\0');
  const std::vector<float>& widths = map.roadway_width().widths();
  for (std::size_t i = 0; i < g.cells().size(); ++i) {
    const CellState s = g.cells()[i];
    if (layer == GridLayer::Width) {
      out[i] = static_cast<char>(s == CellState::Free ? std::min(254L, std::lround(widths[i] / kWidthStep)) : 255);
    } else {
      out[i] = static_cast<char>(s == CellState::Free ? 0 : (s == CellState::Occupied ? 100 : 255));
    }
  }
  return out;
}

}  // namespace drift::codec
