// MapTiles: the finest level stitched back is the map's image as libpng reads it from the
// file, every coarser pixel follows the "any free, else any occupied" rule over its block of
// cells (checked against the grid, not the finer level), and tiles of one value cost nothing.
#include "engine/grid/map_tiles.hpp"

#include <gtest/gtest.h>


#include "engine/core/engine_error.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "tests/support/png_gray.hpp"

namespace drift {
namespace {

cv::Mat decode(const std::string& png) { return test::png_gray(png); }

// The level's tiles decoded and put side by side.
cv::Mat stitch(const MapTiles& tiles, int z) {
  cv::Mat rows;
  for (int y = 0; y < tiles.rows(z); ++y) {
    cv::Mat row;
    for (int x = 0; x < tiles.columns(z); ++x) {
      const cv::Mat t = decode(tiles.tile_png(z, x, y));
      EXPECT_EQ(t.type(), CV_8UC1);
      if (row.empty()) row = t; else cv::hconcat(row, t, row);
    }
    if (rows.empty()) rows = row; else cv::vconcat(rows, row, rows);
  }
  return rows;
}

TEST(MapTiles, LevelsHalveUntilTheMapFitsOneTile) {
  EXPECT_EQ(MapTiles::level_count(1, 1), 1);
  EXPECT_EQ(MapTiles::level_count(256, 100), 1);
  EXPECT_EQ(MapTiles::level_count(257, 100), 2);
  EXPECT_EQ(MapTiles::level_count(512, 512), 2);
  EXPECT_EQ(MapTiles::level_count(513, 10), 3);
  // The 2 km x 1 km level at 0.2 m: 10000 -> 5000 -> 2500 -> 1250 -> 625 -> 313 -> 157.
  EXPECT_EQ(MapTiles::level_count(10000, 5000), 7);
}

TEST(MapTiles, TheFinestLevelIsTheMapImageAsLibpngReadsTheFile) {
  for (const char* name : {"mine_b", "demo"}) {
    const std::string dir = std::string(DRIFT_MAPS_DIR) + "/";
    const OccupancyGrid grid = read_ros_map(dir + name + ".yaml");
    const MapTiles tiles(grid);
    ASSERT_EQ(tiles.levels(), MapTiles::level_count(grid.width(), grid.height()));
    const int finest = tiles.levels() - 1;
    EXPECT_EQ(tiles.columns(finest), (grid.width() + 255) / 256);
    EXPECT_EQ(tiles.rows(finest), (grid.height() + 255) / 256);
    const cv::Mat file = test::png_gray_file(dir + name + ".png");
    ASSERT_FALSE(file.empty()) << name;
    const cv::Mat stitched = stitch(tiles, finest);
    ASSERT_EQ(stitched.size(), file.size()) << name;
    EXPECT_EQ(cv::countNonZero(stitched != file), 0) << name;
    // Level 0 is one tile holding the whole map.
    EXPECT_EQ(tiles.columns(0), 1);
    EXPECT_EQ(tiles.rows(0), 1);
  }
}

TEST(MapTiles, ACoarsePixelIsFreeWhenAnyOfItsCellsIsElseOccupiedWhenAnyIs) {
  // Rock with a one-cell roadway winding through it, an unknown patch and a free room.
  OccupancyGrid grid(1100, 700, 0.1, {}, CellState::Occupied);
  for (int x = 3; x < 1090; ++x) grid.set({x, 300 + (x / 97) % 5}, CellState::Free);
  for (int y = 10; y < 690; ++y) grid.set({517, y}, CellState::Free);
  for (int y = 600; y < 700; ++y)
    for (int x = 0; x < 300; ++x) grid.set({x, y}, CellState::Unknown);
  for (int y = 100; y < 180; ++y)
    for (int x = 800; x < 1000; ++x) grid.set({x, y}, CellState::Free);
  const MapTiles tiles(grid);
  ASSERT_EQ(tiles.levels(), 4);
  for (int z = 0; z < tiles.levels(); ++z) {
    const int block = 1 << (tiles.levels() - 1 - z);
    const cv::Mat img = stitch(tiles, z);
    ASSERT_EQ(img.cols, (grid.width() + block - 1) / block);
    ASSERT_EQ(img.rows, (grid.height() + block - 1) / block);
    int mismatches = 0;
    for (int j = 0; j < img.rows; ++j) {
      for (int i = 0; i < img.cols; ++i) {
        bool free = false, occupied = false;
        for (int r = j * block; r < std::min((j + 1) * block, grid.height()); ++r) {
          for (int x = i * block; x < std::min((i + 1) * block, grid.width()); ++x) {
            const CellState s = grid.at({x, grid.height() - 1 - r});  // image rows from the top
            free |= s == CellState::Free;
            occupied |= s == CellState::Occupied;
          }
        }
        const int want = free ? 254 : (occupied ? 0 : 205);
        mismatches += img.at<std::uint8_t>(j, i) != want;
      }
    }
    EXPECT_EQ(mismatches, 0) << "level " << z;
  }
}

TEST(MapTiles, TilesOfOneValueCostNothingAndAMissingTileIsNotFound) {
  OccupancyGrid grid(2048, 1024, 0.1, {}, CellState::Occupied);
  grid.set({1000, 500}, CellState::Free);
  const MapTiles tiles(grid);
  ASSERT_EQ(tiles.levels(), 4);
  // One tile a level is held, as its PNG: the one with the free cell (its pixel from the
  // top-left of the image).
  std::size_t expected = 0, pixels = 0;
  for (int z = 0; z < tiles.levels(); ++z) {
    const int shift = tiles.levels() - 1 - z;
    const int block = 1 << shift;
    const int w = (2048 + block - 1) / block, h = (1024 + block - 1) / block;
    expected += tiles.tile_png(z, (1000 >> shift) / 256, ((1023 - 500) >> shift) / 256).size();
    pixels += static_cast<std::size_t>(std::min(256, w)) * std::min(256, h);
  }
  EXPECT_EQ(tiles.stored_bytes(), expected);
  EXPECT_LT(tiles.stored_bytes(), pixels / 20);
  // An all-rock tile still decodes to a full tile of rock.
  const cv::Mat rock = decode(tiles.tile_png(3, 0, 0));
  ASSERT_EQ(rock.size(), cv::Size(256, 256));
  EXPECT_EQ(cv::countNonZero(rock), 0);
  for (const auto& [z, x, y] : {std::tuple{4, 0, 0}, {-1, 0, 0}, {3, 8, 0}, {3, 0, 4}, {0, -1, 0}, {0, 1, 0}}) {
    EXPECT_FALSE(tiles.has_tile(z, x, y));
    EXPECT_THROW(
        {
          try {
            (void)tiles.tile_png(z, x, y);
          } catch (const EngineError& e) {
            EXPECT_EQ(e.code(), ErrorCode::NotFound);
            throw;
          }
        },
        EngineError);
  }
}

}  // namespace
}  // namespace drift
