#include "tests/support/ascii_map.hpp"

#include <stdexcept>

namespace drift::test {

AsciiMap parse_ascii_map(const std::vector<std::string>& rows, double resolution) {
  const int h = static_cast<int>(rows.size());
  const int w = h > 0 ? static_cast<int>(rows[0].size()) : 0;
  AsciiMap m{OccupancyGrid(w, h, resolution), {-1, -1}, {-1, -1}};
  for (int j = 0; j < h; ++j) {
    if (static_cast<int>(rows[j].size()) != w) throw std::invalid_argument("ragged ascii map");
    const int y = h - 1 - j;
    for (int x = 0; x < w; ++x) {
      const char c = rows[j][x];
      CellState s = CellState::Free;
      if (c == '#') s = CellState::Occupied;
      else if (c == '?') s = CellState::Unknown;
      else if (c == 'S') m.start = {x, y};
      else if (c == 'G') m.goal = {x, y};
      else if (c != '.') throw std::invalid_argument("unknown ascii map character");
      m.grid.set({x, y}, s);
    }
  }
  return m;
}

}  // namespace drift::test
