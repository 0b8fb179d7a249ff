#include "engine/core/tiled_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace drift {
namespace {

constexpr int kSide = TiledField<int>::kSide;

TEST(TiledField, ReadsItsFillUntilWrittenAndStoresOnlyTilesWrittenOtherwise) {
  TiledField<std::uint16_t> f(3 * kSide + 5, 2 * kSide + 1, 7);  // sides not a multiple of a tile
  EXPECT_EQ(f.at({0, 0}), 7);
  EXPECT_EQ(f.at({3 * kSide + 4, 2 * kSide}), 7);
  f.set({3, 3}, 7);  // the fill: nothing stored
  EXPECT_EQ(f.stored_tiles(), 0u);
  f.set({3 * kSide + 4, 2 * kSide}, 9);  // the last cell, in the last (partial) tile
  f.set({kSide, 0}, 1);
  EXPECT_EQ(f.stored_tiles(), 2u);
  EXPECT_EQ(f.at({3 * kSide + 4, 2 * kSide}), 9);
  EXPECT_EQ(f.at({kSide, 0}), 1);
  EXPECT_EQ(f.at({kSide + 1, 0}), 7);  // the rest of a stored tile is the fill
  EXPECT_EQ(f.at({kSide - 1, 0}), 7);  // the tile beside it is not stored
}

TEST(TiledField, AgreesWithADenseArrayCellForCell) {
  const int w = 100, h = 77;
  TiledField<float> f(w, h, 0.0f);
  std::vector<float> dense(static_cast<std::size_t>(w) * h, 0.0f);
  std::mt19937 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Cell c{static_cast<int>(rng() % w), static_cast<int>(rng() % h)};
    const float v = static_cast<float>(rng() % 5);  // a fifth of the writes are the fill
    f.set(c, v);
    dense[static_cast<std::size_t>(c.y) * w + c.x] = v;
  }
  EXPECT_EQ(f.dense(), dense);
  int visited = 0;
  f.for_each_stored_cell([&](Cell c, float v) {
    ++visited;
    EXPECT_EQ(v, dense[static_cast<std::size_t>(c.y) * w + c.x]);
    EXPECT_TRUE(c.x < w && c.y < h);
  });
  // Each stored tile's cells on the grid: 4 tiles a row, the last 4 cells wide; 3 rows of
  // tiles, the last 13 cells high.
  int expected = 0;
  for (int ty = 0; ty < 3; ++ty) {
    for (int tx = 0; tx < 4; ++tx) {
      bool stored = false;
      for (int y = ty * kSide; y < std::min(h, (ty + 1) * kSide); ++y) {
        for (int x = tx * kSide; x < std::min(w, (tx + 1) * kSide); ++x) stored = stored || dense[static_cast<std::size_t>(y) * w + x] != 0.0f;
      }
      if (stored) expected += (std::min(w, (tx + 1) * kSide) - tx * kSide) * (std::min(h, (ty + 1) * kSide) - ty * kSide);
    }
  }
  EXPECT_EQ(visited, expected);
}

TEST(TiledField, ACopySharesTilesUntilEitherIsWritten) {
  TiledField<std::uint8_t> a(2 * kSide, kSide, 0);
  a.set({1, 1}, 5);
  a.set({kSide + 1, 1}, 6);
  TiledField<std::uint8_t> b = a;
  EXPECT_EQ(a.dense(), b.dense());
  b.set({2, 2}, 8);  // copies the first tile for b only
  EXPECT_EQ(a.at({2, 2}), 0);
  EXPECT_EQ(b.at({2, 2}), 8);
  EXPECT_EQ(b.at({1, 1}), 5);
  a.set({kSide + 1, 1}, 9);  // and a's write leaves b's tile
  EXPECT_EQ(b.at({kSide + 1, 1}), 6);
  EXPECT_EQ(a.at({kSide + 1, 1}), 9);
  EXPECT_NE(a.dense(), b.dense());
  EXPECT_TRUE(b.matches(2 * kSide, kSide));
  EXPECT_FALSE(b.matches(kSide, kSide));  // another size, as A* and the landmarks refuse
}

}  // namespace
}  // namespace drift
