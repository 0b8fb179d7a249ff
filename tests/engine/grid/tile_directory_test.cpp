#include "engine/grid/tile_directory.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "engine/grid/map_file.hpp"
#include "engine/grid/map_image.hpp"
#include "engine/grid/mine_level_generator.hpp"
#include "engine/grid/roadway_layout.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift {
namespace {

namespace fs = std::filesystem;
const std::string kWorldMaps = std::string(DRIFT_SHARED_DATA_DIR) + "/rosmaps/";

void expect_same_map(const OccupancyGrid& a, const OccupancyGrid& b) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  EXPECT_EQ(a.resolution(), b.resolution());
  EXPECT_EQ(a.origin().x, b.origin().x);
  EXPECT_EQ(a.origin().y, b.origin().y);
  EXPECT_EQ(a.origin_yaw(), b.origin_yaw());
  EXPECT_TRUE(a.cells().dense() == b.cells().dense());
}

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

// The ROS test world (free, occupied and unknown cells, a rotated origin), 384 x 384 cells in
// tiles of 64: the same map back, cell by cell, and a file only for the tiles of mixed cells.
TEST(TileDirectory, TurtlebotWorldRoundTripsAndStoresOnlyMixedTiles) {
  const test::ScopedDir dir("tiles");
  OccupancyGrid world = read_ros_map(kWorldMaps + "turtlebot3_world.yaml");
  world.set_origin_yaw(0.25);
  const std::string path = (dir.path() / "world.tiles").string();
  write_tile_directory(world, path, 64);
  const TileIndex index = read_tile_index(path);
  EXPECT_EQ(index.tiles_x, 6);
  EXPECT_EQ(index.tiles_y, 6);
  std::size_t images = 0, unknown = 0;
  for (const TileIndex::Tile& t : index.tiles) {
    images += t.kind == TileIndex::Kind::Image;
    unknown += t.kind == TileIndex::Kind::Unknown;
  }
  EXPECT_GT(unknown, 0u) << "the world's unknown margin fills whole tiles";
  EXPECT_EQ(files_in(path), images + 1) << "one PNG a mixed tile, and the index";
  expect_same_map(read_tile_directory(path), world);
  expect_same_map(read_map_file(path + "/"), world);  // by its name, as drift plan and serve read it
  EXPECT_EQ(index.counts.free, world.count(CellState::Free));
  EXPECT_EQ(index.counts.unknown, world.count(CellState::Unknown));
}

// A mine level whose width and height are not whole tiles: the last column and row of tiles
// are narrower. Most of a mine is rock: those tiles have no file.
TEST(TileDirectory, MineLevelRoundTripsWithPartTilesAndNoFilesForRock) {
  const test::ScopedDir dir("tiles");
  MineLevelParams p;
  p.extent_x_m = 300;
  p.extent_y_m = 150;
  const OccupancyGrid level = rasterize_layout(generate_mine_level(p), 0.25);
  ASSERT_NE(level.width() % 64, 0);
  ASSERT_NE(level.height() % 64, 0);
  const std::string path = (dir.path() / "level.tiles").string();
  write_tile_directory(level, path, 64);  // 16 m tiles
  const TileIndex index = read_tile_index(path);
  std::size_t rock = 0;
  for (const TileIndex::Tile& t : index.tiles) rock += t.kind == TileIndex::Kind::Occupied;
  EXPECT_GT(rock, index.tiles.size() / 10) << rock << " of " << index.tiles.size() << " tiles all rock";
  EXPECT_EQ(files_in(path), index.tiles.size() - rock + 1);
  expect_same_map(read_map_file(path), level);
}

// Writing over a map replaces it whole and leaves nothing beside it.
TEST(TileDirectory, RewriteReplacesTheOldMapAndLeavesNoTemporaries) {
  const test::ScopedDir dir("tiles");
  const std::string path = (dir.path() / "m.tiles").string();
  OccupancyGrid a(100, 70, 0.1, {1, 2}, CellState::Free);
  for (int x = 0; x < 100; ++x) a.set({x, 35}, CellState::Occupied);
  write_tile_directory(a, path, 32);
  const OccupancyGrid b(40, 40, 0.2, {}, CellState::Unknown);
  write_tile_directory(b, path, 16);
  expect_same_map(read_tile_directory(path), b);
  EXPECT_EQ(files_in(path), 1u) << "b is all unknown: only the index";
  std::size_t beside = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) beside += e.path() != fs::path(path);
  EXPECT_EQ(beside, 0u);
}

TEST(TileDirectory, AFailedWriteLeavesNothing) {
  const test::ScopedDir dir("tiles");
  std::ofstream(dir.path() / "file") << "x";
  const OccupancyGrid g(50, 50, 0.1, {}, CellState::Free);
  try {
    write_tile_directory(g, (dir.path() / "file" / "m.tiles").string(), 16);  // under a file
    FAIL() << "wrote under a file";
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError) << e.what();
  }
  EXPECT_EQ(files_in(dir.path()), 1u);
  EXPECT_THROW(write_tile_directory(g, (dir.path() / "m.yaml").string(), 16), EngineError) << "not a .tiles name";
  EXPECT_THROW(write_tile_directory(g, (dir.path() / "m.tiles").string(), 8), EngineError) << "tile side";
}

// A small map written, then spoilt by `spoil`; reading it must throw code with `words` in
// the message.
struct Spoilt : test::ScopedDir {
  Spoilt() : ScopedDir("tiles") {
    OccupancyGrid g(40, 20, 0.1, {}, CellState::Occupied);
    for (int x = 0; x < 40; ++x) g.set({x, 5}, CellState::Free);   // tiles 0-2 0 mixed
    for (int x = 0; x < 16; ++x) g.set({x, 17}, CellState::Free);  // tile 0 1 mixed
    grid = g;
    map = (path() / "m.tiles").string();
    write_tile_directory(g, map, 16);
  }
  std::string index() const { return read_file(tile_index_path(map), 1 << 20); }
  void set_index(const std::string& text) const { std::ofstream(tile_index_path(map), std::ios::binary) << text; }
  void replace(const std::string& from, const std::string& to) const {
    std::string text = index();
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    set_index(text.replace(at, from.size(), to));
  }
  void expect_refused(ErrorCode code, const std::string& words, std::int64_t max_cells = kDefaultMaxCells) const {
    try {
      (void)read_tile_directory(map, max_cells);
      ADD_FAILURE() << "read a spoilt map; wanted: " << words;
    } catch (const EngineError& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
  OccupancyGrid grid;
  std::string map;
};

TEST(TileDirectory, AMissingTileIsNamed) {
  const Spoilt m;
  expect_same_map(read_tile_directory(m.map), m.grid);
  fs::remove(tile_file_path(m.map, 1, 0));
  m.expect_refused(ErrorCode::NotFound, "tile 1 0 is in the index but its file");
}

TEST(TileDirectory, TilesThatDoNotMatchTheIndexAreRefused) {
  {
    const Spoilt m;  // a tile's bytes changed
    std::string png = read_file(tile_file_path(m.map, 0, 1), 1 << 20);
    png[png.size() / 2] ^= 0x20;
    std::ofstream(tile_file_path(m.map, 0, 1), std::ios::binary) << png;
    m.expect_refused(ErrorCode::InvalidFormat, "tile 0 1's file");
  }
  {
    const Spoilt m;  // another tile's file in its place
    fs::copy_file(tile_file_path(m.map, 0, 1), tile_file_path(m.map, 0, 0), fs::copy_options::overwrite_existing);
    m.expect_refused(ErrorCode::InvalidFormat, "does not match the index");
  }
  {
    const Spoilt m;  // a tile the index calls all rock holds roadway: the counts tell
    m.replace("tile 0 0 image", "tile 0 0 occupied #");
    m.expect_refused(ErrorCode::InvalidFormat, "other cell counts than the index's");
  }
  {
    const Spoilt m;  // tile 0 0's file (16 x 16) with its CRC where tile 0 1 (16 x 4) belongs
    const std::string tile = read_file(tile_file_path(m.map, 0, 0), 1 << 20);
    std::ofstream(tile_file_path(m.map, 0, 1), std::ios::binary) << tile;
    const std::string line00 = m.index().substr(m.index().find("tile 0 0 image "), 23);
    const std::string line01 = m.index().substr(m.index().find("tile 0 1 image "), 23);
    m.replace(line01, "tile 0 1 image " + line00.substr(15));
    m.expect_refused(ErrorCode::InvalidFormat, "tile 0 1 is 16 x 16 cells; the index needs 16 x 4");
  }
}

TEST(TileDirectory, ABadIndexIsRefusedByLine) {
  const std::vector<std::pair<std::function<void(const Spoilt&)>, std::string>> cases = {
      {[](const Spoilt& m) { m.replace("tile 2 1 occupied\n", ""); }, "tile 2 1 is not listed"},
      {[](const Spoilt& m) { m.replace("tile 2 1 occupied\n", "tile 2 1 occupied\ntile 2 1 occupied\n"); }, "is listed twice"},
      {[](const Spoilt& m) { m.replace("tile 2 1 occupied\n", "tile 2 1 occupied\ntile 3 0 free\n"); }, "outside the 3 x 2 tiles"},
      {[](const Spoilt& m) { m.replace("tiles: 3 2", "tiles: 3 3"); }, "do not cover 40 x 20 cells"},
      {[](const Spoilt& m) { m.replace("width: 40", "width: 4O"); }, "line 3: width '4O' is not a whole number"},
      {[](const Spoilt& m) { m.replace("height: 20\n", ""); }, "'height' is missing"},
      {[](const Spoilt& m) { m.replace("format: drift-tiles 1", "format: drift-tiles 2"); }, "format must be"},
      {[](const Spoilt& m) { m.replace("tile 2 1 occupied", "tile 2 1 rock"); }, "kind must be"},
      {[](const Spoilt& m) { m.replace("tile 2 1 occupied", "tile 2 1 image"); }, "ends with its file's CRC-32"},
      {[](const Spoilt& m) { m.replace("cells: ", "cells: 1"); }, "do not add up"},
      {[](const Spoilt& m) { m.replace("resolution: 0.1", "resolution: -0.1"); }, "resolution must be"},
      {[](const Spoilt& m) { m.replace("origin: 0 0 0", "origin: 0 nan 0"); }, "origin must be"},
      {[](const Spoilt& m) { m.replace("tile_side: 16", "tile_side: 16\ntile_side: 16"); }, "given twice"},
      {[](const Spoilt& m) { m.replace("tile_side: 16", "colour: red\ntile_side: 16"); }, "unknown key 'colour'"},
  };
  for (const auto& [spoil, words] : cases) {
    const Spoilt m;
    spoil(m);
    m.expect_refused(ErrorCode::InvalidFormat, words);
  }
  const Spoilt gone;
  fs::remove(tile_index_path(gone.map));
  gone.expect_refused(ErrorCode::NotFound, "index.txt");
}

// A map over the cell limit is refused from its index, before a tile is read (here the tiles
// are gone too).
TEST(TileDirectory, AMapOverTheCellLimitIsRefusedFromItsIndex) {
  const Spoilt m;
  for (int tx = 0; tx < 3; ++tx) fs::remove(tile_file_path(m.map, tx, 0));
  m.expect_refused(ErrorCode::TooLarge, "exceeds the limit of 799 cells", 799);
  EXPECT_THROW((void)read_tile_index(m.map), EngineError) << "the tiles are missing";
  m.replace("width: 40", "width: 2000000000");
  m.expect_refused(ErrorCode::InvalidFormat, "width must be 1 to");
}


// An image read a row at a time holds the pixels the whole-image decoder gives: the ROS test
// maps (a P5 PGM, a grey PNG), a colour PNG, a PGM under 8 bits.
TEST(TileDirectory, AnImageReadByRowsIsTheImageDecodedWhole) {
  const test::ScopedDir dir("tiles");
  std::vector<std::string> files = {kWorldMaps + "testmap.pgm", kWorldMaps + "testmap.png", kWorldMaps + "turtlebot3_world.pgm",
                                    std::string(DRIFT_MAPS_DIR) + "/mine_b.png"};
  std::vector<std::uint8_t> rgb(30 * 20 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 37 % 256);
  files.push_back((dir.path() / "rgb.png").string());
  std::ofstream(files.back(), std::ios::binary) << png_bytes(rgb.data(), 30, 20, 3);
  files.push_back((dir.path() / "four_bits.pgm").string());
  std::string pgm = "P5\n# a comment\n7 3\n15\n";
  for (int i = 0; i < 21; ++i) pgm.push_back(static_cast<char>(i % 16));
  std::ofstream(files.back(), std::ios::binary) << pgm;
  for (const std::string& f : files) {
    const MapImage whole = decode_map_image(read_file(f, 1 << 26));
    MapImageRows rows(f);
    ASSERT_EQ(rows.width(), whole.width) << f;
    ASSERT_EQ(rows.height(), whole.height) << f;
    ASSERT_EQ(rows.channels(), whole.channels) << f;
    std::vector<std::uint8_t> read(whole.pixels.size());
    const std::size_t row = static_cast<std::size_t>(whole.width) * whole.channels;
    for (int y = 0; y < whole.height; ++y) rows.read_row(read.data() + row * static_cast<std::size_t>(y));
    EXPECT_TRUE(read == whole.pixels) << f;
    EXPECT_THROW(rows.read_row(read.data()), EngineError) << "past the last row";
  }
}

TEST(TileDirectory, AnImageThatCannotBeReadByRowsSaysWhy) {
  const test::ScopedDir dir("tiles");
  auto refused = [&](const std::string& bytes, const std::string& words) {
    const std::string f = (dir.path() / "x").string();
    std::ofstream(f, std::ios::binary) << bytes;
    try {
      MapImageRows rows(f);
      std::vector<std::uint8_t> row(static_cast<std::size_t>(rows.width()) * rows.channels());
      for (int y = 0; y < rows.height(); ++y) rows.read_row(row.data());
      ADD_FAILURE() << "read: " << words;
    } catch (const EngineError& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidFormat) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused("P2\n2 2\n255\n1 2 3 4\n", "text PGM (P2)");
  refused("P5\n4 4\n255\n0123456789", "truncated (row 2 of 4)");
  refused("P5\n4 4\n65535\n", "8-bit");
  refused("GIF89a", "not a PGM or PNG");
  std::string png = read_file(std::string(DRIFT_MAPS_DIR) + "/mine_b.png", 1 << 24);
  refused(png.substr(0, png.size() / 2), "truncated or corrupt");
  EXPECT_THROW(MapImageRows((dir.path() / "absent").string()), EngineError);
}

// An upload too large to hold goes to tiles as it is read: the same map as the ROS reader's,
// thresholds and negate included; over the cell limit nothing is written.
TEST(TileDirectory, ARosImageWrittenAsTilesRowByRowIsTheRosMap) {
  const test::ScopedDir dir("tiles");
  RosMapInfo world = parse_ros_map_yaml(read_file(kWorldMaps + "turtlebot3_world.yaml", 1 << 16));
  RosMapInfo negated = world;
  negated.negate = true;
  negated.free_thresh = 0.3;
  for (const RosMapInfo& info : {world, negated}) {
    const std::string tiles = (dir.path() / "world.tiles").string();
    const TileIndex index = ros_image_to_tile_directory(kWorldMaps + "turtlebot3_world.pgm", info, tiles, kDefaultMaxCells, 64);
    const OccupancyGrid expected = read_ros_map_image(kWorldMaps + "turtlebot3_world.pgm", info);
    expect_same_map(read_tile_directory(tiles), expected);
    EXPECT_EQ(index.counts.free, expected.count(CellState::Free));
  }
  const RosMapInfo mine = parse_ros_map_yaml(read_file(std::string(DRIFT_MAPS_DIR) + "/mine_b.yaml", 1 << 16));
  const std::string tiles = (dir.path() / "mine.tiles").string();
  ros_image_to_tile_directory(std::string(DRIFT_MAPS_DIR) + "/mine_b.png", mine, tiles);
  expect_same_map(read_tile_directory(tiles), read_ros_map(std::string(DRIFT_MAPS_DIR) + "/mine_b.yaml"));
  try {
    ros_image_to_tile_directory(std::string(DRIFT_MAPS_DIR) + "/mine_b.png", mine, (dir.path() / "big.tiles").string(), 1'000'000);
    ADD_FAILURE() << "over the limit";
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), ErrorCode::TooLarge) << e.what();
  }
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) entries += e.path().filename() != "world.tiles" && e.path().filename() != "mine.tiles";
  EXPECT_EQ(entries, 0u) << "nothing left of the refused one";
}

}  // namespace
}  // namespace drift
