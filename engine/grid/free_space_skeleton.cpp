#include "engine/grid/free_space_skeleton.hpp"

#include <array>
#include <cstddef>

namespace drift {

std::vector<std::uint8_t> free_space_skeleton(const OccupancyGrid& grid) {
  const int w = grid.width(), h = grid.height();
  std::vector<std::uint8_t> on(static_cast<std::size_t>(grid.cell_count()), 0);
  std::vector<CellState> row(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    grid.copy_row(y, 0, w, row.data());
    std::uint8_t* to = on.data() + grid.index({0, y});
    for (int x = 0; x < w; ++x) to[x] = row[static_cast<std::size_t>(x)] == CellState::Free;
  }
  if (w < 3 || h < 3) return on;

  const std::ptrdiff_t W = w;
  // The eight neighbours in Zhang and Suen's order P2..P9: north (the row before), then clockwise.
  const std::array<std::ptrdiff_t, 8> around{-W, -W + 1, 1, W + 1, W, W - 1, -1, -W - 1};
  auto inner = [&](std::ptrdiff_t i) {
    const std::ptrdiff_t x = i % W, y = i / W;
    return x > 0 && y > 0 && x < w - 1 && y < h - 1;
  };

  // Only a pattern pixel with a background neighbour can be removed; the set of those grows
  // only around removed pixels.
  std::vector<std::ptrdiff_t> border;
  std::vector<bool> in_border(on.size(), false);  // a bit a cell: 200 M cells are a whole level
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(on.size()); ++i) {
    if (!on[i] || !inner(i)) continue;
    for (const std::ptrdiff_t d : around) {
      if (!on[i + d]) {
        border.push_back(i);
        in_border[i] = true;
        break;
      }
    }
  }

  std::vector<std::ptrdiff_t> removed;
  auto sub_iteration = [&](int step) {
    removed.clear();
    for (const std::ptrdiff_t i : border) {
      std::array<int, 8> p;
      for (int k = 0; k < 8; ++k) p[k] = on[i + around[k]];
      int a = 0, b = 0;
      for (int k = 0; k < 8; ++k) {
        a += p[k] == 0 && p[(k + 1) % 8] == 1;
        b += p[k];
      }
      // p[0]=P2 (N), p[2]=P4 (E), p[4]=P6 (S), p[6]=P8 (W).
      const int m1 = step == 0 ? p[0] * p[2] * p[4] : p[0] * p[2] * p[6];
      const int m2 = step == 0 ? p[2] * p[4] * p[6] : p[0] * p[4] * p[6];
      if (a == 1 && b >= 2 && b <= 6 && m1 == 0 && m2 == 0) removed.push_back(i);
    }
    for (const std::ptrdiff_t i : removed) on[i] = 0;  // all at once: the rule is parallel
    if (removed.empty()) return false;
    std::size_t kept = 0;
    for (const std::ptrdiff_t i : border) {
      if (on[i]) border[kept++] = i;
      else in_border[i] = false;
    }
    border.resize(kept);
    for (const std::ptrdiff_t i : removed) {
      for (const std::ptrdiff_t d : around) {
        const std::ptrdiff_t n = i + d;
        if (on[n] && !in_border[n] && inner(n)) {
          in_border[n] = true;
          border.push_back(n);
        }
      }
    }
    return true;
  };
  for (;;) {
    const bool first = sub_iteration(0);
    const bool second = sub_iteration(1);
    if (!first && !second) break;
  }
  return on;
}

}  // namespace drift
