#include "engine/grid/roadway_width.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace drift
