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

TEST(TiledField, ATileAllOfOneValueIsNotStoredAfterAFillOrACompaction) {
  const int w = 3 * kSide + 5, h = 2 * kSide + 1;
  TiledField<std::uint8_t> f(w, h, 0);
  std::vector<std::uint8_t> dense(static_cast<std::size_t>(w) * h, 0);
  auto fill = [&](int x0, int y0, int x1, int y1, std::uint8_t v) {
    f.fill(x0, y0, x1, y1, v);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) dense[static_cast<std::size_t>(y) * w + x] = v;
    }
  };
  // Tiles (1, 0) and (2, 0) whole, and parts of (0, 0), (3, 0) and the row above.
  fill(kSide - 3, 0, 3 * kSide + 1, kSide + 2, 4);
  EXPECT_EQ(f.dense(), dense);
  EXPECT_EQ(f.at({kSide + 7, 5}), 4);
  EXPECT_EQ(f.stored_tiles(), 2u + 4u);
  // The last tile of the first row, 5 cells wide on the grid, filled whole: not stored.
  fill(3 * kSide, 0, w - 1, kSide - 1, 6);
  EXPECT_EQ(f.stored_tiles(), 1u + 4u);
  EXPECT_EQ(f.dense(), dense);
  // Tile (0, 1) written cell by cell to one value is stored until compacted.
  for (int y = kSide; y < 2 * kSide; ++y) {
    for (int x = 0; x < kSide; ++x) f.set({x, y}, 9), dense[static_cast<std::size_t>(y) * w + x] = 9;
  }
  EXPECT_EQ(f.stored_tiles(), 5u);
  f.compact();
  EXPECT_EQ(f.stored_tiles(), 4u);
  EXPECT_EQ(f.dense(), dense);
  EXPECT_EQ(f.at({3, kSide + 3}), 9);
  f.set({3, kSide + 3}, 9);  // its own value: still not stored
  EXPECT_EQ(f.stored_tiles(), 4u);
  f.set({3, kSide + 3}, 1);  // another: stored again, the rest of it still 9
  dense[static_cast<std::size_t>(kSide + 3) * w + 3] = 1;
  EXPECT_EQ(f.stored_tiles(), 5u);
  EXPECT_EQ(f.dense(), dense);
  EXPECT_EQ(f.largest(), 9);
}

TEST(TiledField, RunsRowsAndDifferencesReadAsADenseArrayDoes) {
  const int w = 150, h = 70;
  std::mt19937 rng(11);
  TiledField<std::uint8_t> a(w, h, 2);
  std::vector<std::uint8_t> da(static_cast<std::size_t>(w) * h, 2);
  for (int i = 0; i < 30; ++i) {  // boxes of one value, then single cells
    const int x0 = static_cast<int>(rng() % w), y0 = static_cast<int>(rng() % h);
    const int x1 = std::min(w - 1, x0 + static_cast<int>(rng() % 70)), y1 = std::min(h - 1, y0 + static_cast<int>(rng() % 50));
    const auto v = static_cast<std::uint8_t>(rng() % 3);
    a.fill(x0, y0, x1, y1, v);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) da[static_cast<std::size_t>(y) * w + x] = v;
    }
  }
  for (int i = 0; i < 300; ++i) {
    const Cell c{static_cast<int>(rng() % w), static_cast<int>(rng() % h)};
    const auto v = static_cast<std::uint8_t>(rng() % 3);
    a.set(c, v);
    da[static_cast<std::size_t>(c.y) * w + c.x] = v;
  }
  a.compact();
  ASSERT_EQ(a.dense(), da);
  for (int i = 0; i < 200; ++i) {
    const int y = static_cast<int>(rng() % h), x0 = static_cast<int>(rng() % w), n = static_cast<int>(rng() % (w - x0)) + 1;
    std::vector<std::uint8_t> row(static_cast<std::size_t>(n));
    a.copy_row(y, x0, n, row.data());
    EXPECT_TRUE(std::equal(row.begin(), row.end(), da.begin() + static_cast<std::ptrdiff_t>(y) * w + x0)) << y << " " << x0 << " " << n;
    const TiledField<std::uint8_t>::Run r = a.run_at({x0, y});
    EXPECT_EQ(r.n, std::min((x0 / kSide + 1) * kSide, w) - x0);  // to the end of the tile or of the grid
    for (int k = 0; k < r.n; ++k) EXPECT_EQ(r.cells ? r.cells[k] : r.value, da[static_cast<std::size_t>(y) * w + x0 + k]);
  }
  // A copy with some cells changed (some back to their value, some whole tiles): its
  // differences are the cells that differ.
  TiledField<std::uint8_t> b = a;
  std::vector<std::uint8_t> db = da;
  b.fill(kSide, kSide, 2 * kSide - 1, 2 * kSide - 1, 1);
  for (int y = kSide; y < 2 * kSide; ++y) {
    for (int x = kSide; x < 2 * kSide; ++x) db[static_cast<std::size_t>(y) * w + x] = 1;
  }
  for (int i = 0; i < 100; ++i) {
    const Cell c{static_cast<int>(rng() % w), static_cast<int>(rng() % h)};
    const auto v = static_cast<std::uint8_t>(rng() % 3);
    b.set(c, v);
    db[static_cast<std::size_t>(c.y) * w + c.x] = v;
  }
  std::vector<std::size_t> found, expected;
  b.for_each_difference(a, [&](Cell c) { found.push_back(static_cast<std::size_t>(c.y) * w + c.x); });
  for (std::size_t k = 0; k < da.size(); ++k) {
    if (da[k] != db[k]) expected.push_back(k);
  }
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, expected);
  EXPECT_FALSE(expected.empty());
  EXPECT_EQ(a.dense(), da);  // the copy's writes left a alone
}

}  // namespace
}  // namespace drift
