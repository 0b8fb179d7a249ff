#include "engine/grid/roadway_width.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <unordered_map>

namespace drift {

namespace {

constexpr int kDirections[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};  // the order W's ties follow

// A cell's chord in 32 bits: its length in cells (0: none), half the distance in cells from
// the cell to its midpoint doubled, rounded down (the parity is the length's), and whether
// it runs diagonally. A chord is only kept if it is the shortest of the four through the
// cell, so its length is at most the grid's shorter side: under 2^16 cells within A*'s
// 2^32-cell limit; longer runs are offered as none (a chord of 65535 cells stands for them,
// never the shortest).
struct Chord {
  static constexpr std::uint32_t kLengthBits = 16, kMaxLength = (1u << kLengthBits) - 1;
  static std::uint32_t pack(int length, int i, bool diagonal) {
    const auto l = static_cast<std::uint32_t>(std::min<int>(length, kMaxLength));
    const auto twice_offset = static_cast<std::uint32_t>(std::abs(2 * i - (length - 1)));
    return l | (std::min(twice_offset >> 1, 0x7fffu) << kLengthBits) | (diagonal ? 1u << 31 : 0u);
  }
  static int length(std::uint32_t v) { return static_cast<int>(v & kMaxLength); }
  static double step(std::uint32_t v, double res) { return (v >> 31) ? res * std::sqrt(2.0) : res; }
  static float width(std::uint32_t v, double res) {
    return length(v) == 0 ? 0.0f : static_cast<float>(length(v) * step(v, res));
  }
  static float offset(std::uint32_t v, double res) {
    if (length(v) == 0) return 0.0f;
    const std::uint32_t twice = (((v >> kLengthBits) & 0x7fffu) << 1) | static_cast<std::uint32_t>((length(v) - 1) & 1);
    return static_cast<float>(static_cast<double>(twice) / 2.0 * step(v, res));
  }
};

// The chord through a run of `length` free cells, offered to its cell `i`: kept if shorter
// than what the cell has (the one rule for W and o, for the whole grid and for an update).
void offer(Cell c, int length, int i, int dx, int dy, double res, TiledField<std::uint32_t>& chords) {
  const bool diagonal = dx != 0 && dy != 0;
  const std::uint32_t mine = Chord::pack(length, i, diagonal);
  const std::uint32_t had = chords.at(c);
  if (Chord::length(had) == 0 || Chord::width(mine, res) < Chord::width(had, res)) chords.set(c, mine);
}

// Walks every line of the grid in direction (dx, dy) and, for each free run, offers each of
// its cells the run's chord length and the cell's offset from the run's midpoint.
void scan_direction(const OccupancyGrid& grid, int dx, int dy, TiledField<std::uint32_t>& chords) {
  const int w = grid.width();
  const int h = grid.height();
  const double res = grid.resolution();
  auto offer_run = [&](Cell first, int length) {
    for (int i = 0; i < length; ++i) {
      offer({first.x + i * dx, first.y + i * dy}, length, i, dx, dy, res, chords);
    }
  };
  // A line starts at every cell whose predecessor (x - dx, y - dy) lies outside the grid.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (grid.contains({x - dx, y - dy})) continue;
      Cell run_start{};
      int run = 0;
      for (Cell c{x, y}; grid.contains(c); c = {c.x + dx, c.y + dy}) {
        if (grid.at(c) == CellState::Free) {
          if (run == 0) run_start = c;
          ++run;
        } else if (run > 0) {
          offer_run(run_start, run);
          run = 0;
        }
      }
      if (run > 0) offer_run(run_start, run);
    }
  }
}

// The free run through free cell c in direction (dx, dy): its first cell and length.
std::pair<Cell, int> run_through(const OccupancyGrid& grid, Cell c, int dx, int dy) {
  Cell first = c;
  while (grid.is_free({first.x - dx, first.y - dy})) first = {first.x - dx, first.y - dy};
  int length = 1;
  while (grid.is_free({first.x + length * dx, first.y + length * dy})) ++length;
  return {first, length};
}

}  // namespace

RoadwayWidth::RoadwayWidth(const OccupancyGrid& grid)
    : width_(grid.width()), height_(grid.height()), resolution_(grid.resolution()), chords_(width_, height_, 0u) {
  for (const auto& [dx, dy] : kDirections) scan_direction(grid, dx, dy, chords_);
}

float RoadwayWidth::width_at(Cell c) const { return Chord::width(chords_.at(c), resolution_); }
float RoadwayWidth::centre_offset_at(Cell c) const { return Chord::offset(chords_.at(c), resolution_); }

std::vector<Cell> RoadwayWidth::block(const OccupancyGrid& grid, std::span<const Cell> blocked) {
  // The cells whose chord in some direction ran through a blocked cell: the free runs beside
  // it in the grid after the change. Each keeps the runs found for it, so a long roadway's
  // run is walked once, not once a cell.
  struct Run {
    int length = 0, i = 0;  // 0: not found yet
  };
  struct Changed {
    Cell c;
    Run runs[4];
  };
  std::vector<Changed> changed;
  std::unordered_map<std::size_t, std::size_t> position;  // cell index -> changed
  auto idx = [&](Cell c) { return static_cast<std::size_t>(grid.index(c)); };
  auto list = [&](Cell c) -> Changed& {
    const auto [it, added] = position.try_emplace(idx(c), changed.size());
    if (added) changed.push_back({c, {}});
    return changed[it->second];
  };
  for (const Cell b : blocked) {
    if (!grid.contains(b) || grid.at(b) == CellState::Free) continue;
    list(b);
    for (int d = 0; d < 4; ++d) {
      const auto [dx, dy] = kDirections[d];
      for (const int side : {-1, 1}) {
        const Cell n{b.x + side * dx, b.y + side * dy};
        if (!grid.is_free(n)) continue;
        if (const auto it = position.find(idx(n)); it != position.end() && changed[it->second].runs[d].length > 0) continue;
        const auto [first, length] = run_through(grid, n, dx, dy);
        for (int i = 0; i < length; ++i) list({first.x + i * dx, first.y + i * dy}).runs[d] = {length, i};
      }
    }
  }
  // Each of them again from scratch, its four chords in the constructor's order.
  for (Changed& ch : changed) {
    chords_.set(ch.c, 0u);
    if (grid.at(ch.c) == CellState::Free) {
      for (int d = 0; d < 4; ++d) {
        const auto [dx, dy] = kDirections[d];
        Run run = ch.runs[d];
        if (run.length == 0) {
          const auto [first, length] = run_through(grid, ch.c, dx, dy);
          run = {length, dx != 0 ? ch.c.x - first.x : ch.c.y - first.y};
        }
        offer(ch.c, run.length, run.i, dx, dy, grid.resolution(), chords_);
      }
    }
  }
  std::vector<Cell> cells;
  cells.reserve(changed.size());
  for (const Changed& ch : changed) cells.push_back(ch.c);
  return cells;
}

}  // namespace drift
