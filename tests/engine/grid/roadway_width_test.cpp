#include "engine/grid/roadway_width.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "engine/grid/ros_map_io.hpp"
#include "tests/support/ascii_map.hpp"

namespace drift {
namespace {

TEST(RoadwayWidth, StraightRoadwayWidthAndCentreOffset) {
  // A horizontal roadway 5 cells wide, 0.5 m per cell: W = 2.5 m everywhere.
  const auto m = test::parse_ascii_map({
      "####################",
      "....................",
      "....................",
      "....................",
      "....................",
      "....................",
      "####################",
  }, 0.5);
  const RoadwayWidth w(m.grid);
  for (int y = 1; y <= 5; ++y) {
    EXPECT_FLOAT_EQ(w.width_at({10, y}), 2.5f) << "row " << y;
  }
  EXPECT_FLOAT_EQ(w.centre_offset_at({10, 3}), 0.0f);
  EXPECT_FLOAT_EQ(w.centre_offset_at({10, 2}), 0.5f);
  EXPECT_FLOAT_EQ(w.centre_offset_at({10, 1}), 1.0f);
  EXPECT_FLOAT_EQ(w.centre_offset_at({10, 5}), 1.0f);
  EXPECT_FLOAT_EQ(w.width_at({10, 0}), 0.0f);  // a wall cell
}

TEST(RoadwayWidth, DiagonalRoadwayUsesTheShortestChord) {
  // A roadway at 45 degrees: the horizontal and vertical chords are 4 cells, the
  // anti-diagonal one 2 cells of sqrt 2, which is the true cross-section.
  const auto m = test::parse_ascii_map({
      "#####....",
      "####....#",
      "###....##",
      "##....###",
      "#....####",
      "....#####",
  });
  const RoadwayWidth w(m.grid);
  EXPECT_NEAR(w.width_at({3, 2}), 2.0 * std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(w.width_at({4, 2}), 2.0 * std::sqrt(2.0), 1e-5);
}

TEST(RoadwayWidth, SingleFreeCell) {
  const auto m = test::parse_ascii_map({"###", "#.#", "###"}, 0.1);
  const RoadwayWidth w(m.grid);
  EXPECT_FLOAT_EQ(w.width_at({1, 1}), 0.1f);
  EXPECT_FLOAT_EQ(w.centre_offset_at({1, 1}), 0.0f);
}

// W and o as floats, cell by cell, the plain way: each free cell's four runs walked from the
// cell itself, the shortest kept (the first of equals, in the order x, y and the two
// diagonals). The 4-byte chords must read back as exactly these bits.
TEST(RoadwayWidth, ChordsReadBackAsTheFloatsOfAPlainWalk) {
  const OccupancyGrid g = read_ros_map(std::string(DRIFT_MAPS_DIR) + "/mine_b.yaml");
  const RoadwayWidth w(g);
  const int dirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  std::int64_t checked = 0, differ = 0;
  for (int y = 0; y < g.height(); y += 3) {
    for (int x = 0; x < g.width(); x += 3) {
      float width = 0.0f, offset = 0.0f;
      if (g.is_free({x, y})) {
        width = std::numeric_limits<float>::infinity();
        for (const auto& d : dirs) {
          int back = 0, ahead = 0;
          while (g.is_free({x - (back + 1) * d[0], y - (back + 1) * d[1]})) ++back;
          while (g.is_free({x + (ahead + 1) * d[0], y + (ahead + 1) * d[1]})) ++ahead;
          const int length = back + ahead + 1;
          const double step = g.resolution() * std::sqrt(double(d[0] * d[0] + d[1] * d[1]));
          const auto chord = static_cast<float>(length * step);
          if (chord < width) {
            width = chord;
            offset = static_cast<float>(std::abs(back - (length - 1) / 2.0) * step);
          }
        }
      }
      ++checked;
      const float got_w = w.width_at(Cell{x, y}), got_o = w.centre_offset_at(Cell{x, y});
      differ += std::memcmp(&got_w, &width, sizeof width) != 0 || std::memcmp(&got_o, &offset, sizeof offset) != 0;
    }
  }
  EXPECT_GT(checked, 100000);
  EXPECT_EQ(differ, 0);
}

}  // namespace
}  // namespace drift
