#include "engine/grid/distance_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <random>
#include <utility>

#include "engine/grid/map_file.hpp"
#include "engine/grid/squared_distance.hpp"

#include "tests/support/ascii_map.hpp"

namespace drift {
namespace {

TEST(DistanceField, MapEdgeCountsAsObstacle) {
  const OccupancyGrid g(1, 1, 0.5);
  const DistanceField d(g);
  EXPECT_FLOAT_EQ(d.at({0, 0}), 0.5f);
}

TEST(DistanceField, EuclideanDistanceToNearestNonFreeCellCentre) {
  const auto m = test::parse_ascii_map({
      "...........",
      "...........",
      "...........",
      ".....#.....",
      "...........",
      "...........",
      "...........",
  }, 0.1);
  const DistanceField d(m.grid);
  // The obstacle is at (5, 3); the map edge is 4 cells from it on every side.
  EXPECT_FLOAT_EQ(d.at({5, 3}), 0.0f);
  EXPECT_NEAR(d.at({6, 3}), 0.1, 1e-6);
  EXPECT_NEAR(d.at({6, 4}), 0.1 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(d.at({7, 4}), 0.1 * std::sqrt(5.0), 1e-6);
  EXPECT_NEAR(d.at({5, 6}), 0.1, 1e-6);  // the top edge is nearer than the obstacle
}

TEST(DistanceField, UnknownCellsAreNotFree) {
  const auto m = test::parse_ascii_map({"...?..."});
  const DistanceField d(m.grid);
  EXPECT_FLOAT_EQ(d.at({3, 0}), 0.0f);
  EXPECT_FLOAT_EQ(d.at({2, 0}), 1.0f);
}

TEST(DistanceField, AllObstacleMapIsZero) {
  const OccupancyGrid g(4, 3, 1.0, {}, CellState::Occupied);
  const DistanceField d(g);
  for (float v : d.values().dense()) EXPECT_EQ(v, 0.0f);
  EXPECT_EQ(d.values().stored_tiles(), 0u);
}

TEST(DistanceField, PointClearanceIsConservative) {
  const auto m = test::parse_ascii_map({
      ".........",
      ".........",
      ".........",
      ".........",
      "#........",
  }, 1.0);
  const DistanceField d(m.grid);
  const float c = d.point_clearance(m.grid, {4.9, 2.9});
  // The exact distance from (4.9, 2.9) to anything blocked: the map's top edge at y = 5
  // (the obstacle square [0,1]x[0,1] is 4.34 m away, the other edges farther than 2.1 m).
  const double exact = 5.0 - 2.9;
  EXPECT_LE(c, exact);
  EXPECT_GT(c, 0.0f);
  EXPECT_EQ(d.point_clearance(m.grid, {-1.0, 0.0}), 0.0f);
}


// OpenCV's exact transform of the whole map with a ring of obstacle round it, [m]: the field
// as it was computed before it was computed in strips.
std::vector<float> opencv_field(const OccupancyGrid& g) {
  cv::Mat free_mask(g.height() + 2, g.width() + 2, CV_8U, cv::Scalar(0));
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) free_mask.at<std::uint8_t>(y + 1, x + 1) = g.at({x, y}) == CellState::Free ? 255 : 0;
  }
  cv::Mat dist;
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  std::vector<float> out;
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) out.push_back(dist.at<float>(y + 1, x + 1) * static_cast<float>(g.resolution()));
  }
  return out;
}

std::size_t cells_differing(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) n += std::memcmp(&a[k], &b[k], sizeof(float)) != 0;
  return n;
}

// On the bundled mines (at most 2000 cells wide) the field equals OpenCV's, bit for bit, in
// strips of any height.
TEST(DistanceField, EqualsOpenCVsExactTransformOnTheBundledMapsInStripsOfAnyHeight) {
  for (const char* name : {"demo", "mine_a", "mine_b"}) {
    const OccupancyGrid g = read_map_file(std::string(DRIFT_MAPS_DIR) + "/" + name + ".yaml");
    const std::vector<float> peer = opencv_field(g);
    for (const int rows : {1, 7, 512, g.height()}) {
      EXPECT_EQ(cells_differing(DistanceField(g, rows).values().dense(), peer), 0u) << name << ", strips of " << rows << " rows";
    }
  }
}

// Past 4096 columns OpenCV's transform, which works in floats, goes wrong (non-free cells
// with a clearance, free ones with the wrong one); the field stays exact: every cell against
// the nearest obstacle found by search.
TEST(DistanceField, IsExactOnRowsPastOpenCVsLimitOf4096Cells) {
  const int w = 6000, h = 24;
  OccupancyGrid g(w, h, 0.1);
  std::mt19937 rng(11);
  for (int i = 0; i < 4000; ++i) g.set({static_cast<int>(rng() % w), static_cast<int>(rng() % h)}, CellState::Occupied);
  for (int x = 2000; x < 5000; ++x) {
    for (int y = 0; y < h; ++y) g.set({x, y}, (x + y) % 2 ? CellState::Free : CellState::Unknown);
  }
  const std::vector<float> field = DistanceField(g, 5).values().dense();
  std::size_t wrong = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::int64_t best = 0;
      if (g.at({x, y}) == CellState::Free) {
        const std::int64_t edge = std::min({x + 1, w - x, y + 1, h - y});
        best = edge * edge;
        for (int dx = 0; static_cast<std::int64_t>(dx) * dx < best; ++dx) {
          for (const int cx : {x - dx, x + dx}) {
            if (cx < 0 || cx >= w) continue;
            for (int cy = 0; cy < h; ++cy) {
              if (g.at({cx, cy}) != CellState::Free) best = std::min<std::int64_t>(best, std::int64_t{dx} * dx + std::int64_t{cy - y} * (cy - y));
            }
          }
        }
      }
      const float expected = std::sqrt(static_cast<float>(best)) * 0.1f;
      wrong += std::memcmp(&field[static_cast<std::size_t>(y) * w + x], &expected, sizeof(float)) != 0;
    }
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(cells_differing(opencv_field(g), field), 100u) << "OpenCV's transform was exact here: the test no longer shows why ours is used";
}

// The transform to marked cells (a replan's window, the DWA's path field) against OpenCV's on
// a 300 x 200 image, and against a search on one 5000 cells wide, where OpenCV's is not exact.
TEST(DistanceField, TheTransformToMarkedCellsIsOpenCVsBelow4096CellsAndExactPastThem) {
  std::mt19937 rng(5);
  for (const auto& [w, h] : {std::pair{300, 200}, std::pair{5000, 6}}) {
    std::vector<std::uint8_t> marks(static_cast<std::size_t>(w) * h, 0);
    cv::Mat mask(h, w, CV_8U, cv::Scalar(255));
    std::vector<Cell> marked;
    for (int i = 0; i < 40; ++i) {
      const Cell c{static_cast<int>(rng() % w), static_cast<int>(rng() % h)};
      marks[static_cast<std::size_t>(c.y) * w + c.x] = 1;
      mask.at<std::uint8_t>(c.y, c.x) = 0;
      marked.push_back(c);
    }
    const std::vector<std::int64_t> d2 = squared_distances_to_marked(marks, w, h);
    cv::Mat dist;
    cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    std::size_t wrong = 0, unlike_opencv = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        std::int64_t best = SquaredDistance1D::kFar;
        for (const Cell c : marked) best = std::min<std::int64_t>(best, std::int64_t{c.x - x} * (c.x - x) + std::int64_t{c.y - y} * (c.y - y));
        wrong += d2[static_cast<std::size_t>(y) * w + x] != best;
        const float ours = root_of(best), theirs = dist.at<float>(y, x);
        unlike_opencv += std::memcmp(&ours, &theirs, sizeof(float)) != 0;
      }
    }
    EXPECT_EQ(wrong, 0u) << w << " x " << h;
    if (w <= 4096) EXPECT_EQ(unlike_opencv, 0u) << w << " x " << h;
    else EXPECT_GT(unlike_opencv, 0u) << "OpenCV's transform was exact " << w << " cells wide";
  }
}

TEST(DistanceField, StoresOnlyTheTilesOfFreeCells) {
  // A 10 x 10 room in one tile of rock: one tile stored of 64.
  OccupancyGrid g(8 * TiledField<float>::kSide, 8 * TiledField<float>::kSide, 0.1, {}, CellState::Occupied);
  for (int y = 40; y < 50; ++y) {
    for (int x = 100; x < 110; ++x) g.set({x, y}, CellState::Free);
  }
  const DistanceField d(g);
  EXPECT_EQ(d.values().stored_tiles(), 1u);
  EXPECT_FLOAT_EQ(d.at({100, 40}), 0.1f);
  EXPECT_FLOAT_EQ(d.largest(), 0.5f);
}

}  // namespace
}  // namespace drift
