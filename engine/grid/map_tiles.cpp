#include "engine/grid/map_tiles.hpp"

#include <algorithm>

#include "engine/core/engine_error.hpp"
#include "engine/grid/map_image.hpp"
#include "engine/grid/ros_map_io.hpp"

namespace drift {

namespace {

constexpr std::uint8_t kFree = map_saver_value(CellState::Free);
constexpr std::uint8_t kOccupied = map_saver_value(CellState::Occupied);
constexpr std::uint8_t kUnknown = map_saver_value(CellState::Unknown);

int halve(int n) { return (n + 1) / 2; }

// The next coarser image: a pixel per 2 x 2 block (the last row or column may be half a block).
std::vector<std::uint8_t> coarser(const std::vector<std::uint8_t>& fine, int width, int height) {
  const int w = halve(width), h = halve(height);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(w) * h);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      bool free = false, occupied = false;
      for (int dj = 0; dj < 2; ++dj) {
        const int y = 2 * j + dj;
        if (y >= height) break;
        for (int di = 0; di < 2; ++di) {
          const int x = 2 * i + di;
          if (x >= width) break;
          const std::uint8_t v = fine[static_cast<std::size_t>(y) * width + x];
          free |= v == kFree;
          occupied |= v == kOccupied;
        }
      }
      out[static_cast<std::size_t>(j) * w + i] = free ? kFree : (occupied ? kOccupied : kUnknown);
    }
  }
  return out;
}

}  // namespace

int MapTiles::level_count(int width, int height) {
  int levels = 1;
  for (int side = std::max(width, height); side > kTileSize; side = halve(side)) ++levels;
  return levels;
}

MapTiles::Level MapTiles::cut(const std::vector<std::uint8_t>& image, int width, int height) {
  Level level;
  level.width = width;
  level.height = height;
  level.columns = (width + kTileSize - 1) / kTileSize;
  level.rows = (height + kTileSize - 1) / kTileSize;
  level.tiles.resize(static_cast<std::size_t>(level.columns) * level.rows);
  for (int ty = 0; ty < level.rows; ++ty) {
    for (int tx = 0; tx < level.columns; ++tx) {
      const int x0 = tx * kTileSize, y0 = ty * kTileSize;
      const int tw = std::min(kTileSize, width - x0), th = std::min(kTileSize, height - y0);
      Tile& tile = level.tiles[static_cast<std::size_t>(ty) * level.columns + tx];
      tile.value = image[static_cast<std::size_t>(y0) * width + x0];
      bool uniform = true;
      for (int y = y0; y < y0 + th && uniform; ++y) {
        const std::uint8_t* row = image.data() + static_cast<std::size_t>(y) * width + x0;
        uniform = std::all_of(row, row + tw, [&](std::uint8_t v) { return v == tile.value; });
      }
      if (uniform) continue;
      std::vector<std::uint8_t> pixels(static_cast<std::size_t>(tw) * th);
      for (int y = 0; y < th; ++y) {
        const std::uint8_t* row = image.data() + static_cast<std::size_t>(y0 + y) * width + x0;
        std::copy(row, row + tw, pixels.begin() + static_cast<std::ptrdiff_t>(y) * tw);
      }
      tile.png = png_bytes(pixels.data(), tw, th);
    }
  }
  return level;
}

MapTiles::MapTiles(const OccupancyGrid& grid) {
  int width = grid.width(), height = grid.height();
  std::uint64_t hash = 14695981039346656037ull;
  const auto mix = [&hash](std::uint64_t byte) { hash = (hash ^ byte) * 1099511628211ull; };
  for (int shift = 0; shift < 32; shift += 8) {
    mix((static_cast<std::uint32_t>(width) >> shift) & 0xff);
    mix((static_cast<std::uint32_t>(height) >> shift) & 0xff);
  }
  std::vector<CellState> row(static_cast<std::size_t>(width));
  for (int y = 0; y < height; ++y) {
    grid.copy_row(y, 0, width, row.data());
    for (const CellState c : row) mix(static_cast<std::uint64_t>(c));
  }
  fingerprint_ = hash;
  std::vector<std::uint8_t> image = ros_map_pixels(grid);
  const int count = level_count(width, height);
  levels_.resize(static_cast<std::size_t>(count));
  for (int z = count - 1; z >= 0; --z) {
    levels_[static_cast<std::size_t>(z)] = cut(image, width, height);
    if (z == 0) break;
    image = coarser(image, width, height);
    width = halve(width);
    height = halve(height);
  }
}

int MapTiles::columns(int z) const { return z >= 0 && z < levels() ? levels_[static_cast<std::size_t>(z)].columns : 0; }
int MapTiles::rows(int z) const { return z >= 0 && z < levels() ? levels_[static_cast<std::size_t>(z)].rows : 0; }

bool MapTiles::has_tile(int z, int x, int y) const { return x >= 0 && y >= 0 && x < columns(z) && y < rows(z); }

std::string MapTiles::tile_png(int z, int x, int y) const {
  if (!has_tile(z, x, y)) {
    throw EngineError(ErrorCode::NotFound, "no tile " + std::to_string(z) + "/" + std::to_string(x) + "/" + std::to_string(y) +
                                               ": the map has levels 0-" + std::to_string(levels() - 1) +
                                               (z >= 0 && z < levels() ? ", and level " + std::to_string(z) + " has " +
                                                                             std::to_string(columns(z)) + " x " +
                                                                             std::to_string(rows(z)) + " tiles"
                                                                       : std::string()));
  }
  const Level& level = levels_[static_cast<std::size_t>(z)];
  const Tile& tile = level.tiles[static_cast<std::size_t>(y) * level.columns + x];
  const int tw = std::min(kTileSize, level.width - x * kTileSize), th = std::min(kTileSize, level.height - y * kTileSize);
  if (!tile.png.empty()) return tile.png;
  const std::vector<std::uint8_t> uniform(static_cast<std::size_t>(tw) * th, tile.value);
  return png_bytes(uniform.data(), tw, th);
}

std::size_t MapTiles::stored_bytes() const {
  std::size_t bytes = 0;
  for (const Level& level : levels_) {
    for (const Tile& tile : level.tiles) bytes += tile.png.size();
  }
  return bytes;
}

}  // namespace drift
