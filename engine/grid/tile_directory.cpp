#include "engine/grid/tile_directory.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "engine/core/number_text.hpp"
#include "engine/grid/map_image.hpp"
#include "engine/grid/ros_map_io.hpp"

namespace drift {

namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kMaxIndexBytes = 64ull << 20;  // a line a tile: millions of tiles
constexpr const char* kFormat = "drift-tiles 1";

[[noreturn]] void bad_index(const std::string& what) {
  throw EngineError(ErrorCode::InvalidFormat, "tile index: " + what);
}

const char* kind_name(TileIndex::Kind k) {
  switch (k) {
    case TileIndex::Kind::Free: return "free";
    case TileIndex::Kind::Occupied: return "occupied";
    case TileIndex::Kind::Unknown: return "unknown";
    case TileIndex::Kind::Image: return "image";
  }
  return "";
}

// A uniform tile's kind and its cells' state, both ways.
TileIndex::Kind kind_of_state(CellState s) {
  return s == CellState::Free ? TileIndex::Kind::Free
                              : (s == CellState::Occupied ? TileIndex::Kind::Occupied : TileIndex::Kind::Unknown);
}
CellState state_of_kind(TileIndex::Kind k) {
  return k == TileIndex::Kind::Free ? CellState::Free : (k == TileIndex::Kind::Occupied ? CellState::Occupied : CellState::Unknown);
}

std::uint32_t crc_of(const std::string& bytes) {
  // zlib's crc32 takes a uInt length; a tile is far below 4 GB.
  return static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::vector<std::string> words_of(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

long long whole(const std::string& word, int line, const std::string& what) {
  const auto v = parse_integer(word);
  if (!v) bad_index("line " + std::to_string(line) + ": " + what + " '" + word + "' is not a whole number");
  return *v;
}

// The cells a tile covers: [x0, x0 + w) x [y0, y0 + h); the last column and row of tiles
// may be narrower.
struct TileBox {
  int x0, y0, w, h;
};
TileBox box_of(const TileIndex& index, int tx, int ty) {
  const int x0 = tx * index.tile_side, y0 = ty * index.tile_side;
  return {x0, y0, std::min(index.tile_side, index.width - x0), std::min(index.tile_side, index.height - y0)};
}

}  // namespace

std::string tile_index_path(const std::string& dir) { return (fs::path(dir) / "index.txt").string(); }

std::string tile_file_path(const std::string& dir, int tx, int ty) {
  return (fs::path(dir) / (std::to_string(tx) + "_" + std::to_string(ty) + ".png")).string();
}

TileIndex parse_tile_index(const std::string& text, std::int64_t max_cells) {
  TileIndex index;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::vector<std::string> seen;  // header keys, each once
  struct TileLine {
    int line;
    std::vector<std::string> words;
  };
  std::vector<TileLine> tile_lines;
  while (std::getline(in, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const std::vector<std::string> words = words_of(line);
    if (words.empty()) continue;
    const std::string at = "line " + std::to_string(number) + ": ";
    if (words[0] == "tile") {
      tile_lines.push_back({number, words});
      continue;
    }
    const auto colon = line.find(':');
    if (colon == std::string::npos) bad_index(at + "expected 'key: value' or 'tile X Y KIND [CRC]'");
    const std::vector<std::string> key_words = words_of(line.substr(0, colon));
    const std::vector<std::string> values = words_of(line.substr(colon + 1));
    if (key_words.size() != 1) bad_index(at + "expected one key before ':'");
    const std::string& key = key_words[0];
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) bad_index(at + "'" + key + "' given twice");
    seen.push_back(key);
    auto need = [&](std::size_t n) {
      if (values.size() != n) bad_index(at + "'" + key + "' takes " + std::to_string(n) + " value(s)");
    };
    if (key == "format") {
      if (words_of(line.substr(colon + 1)) != words_of(kFormat)) bad_index(at + "format must be '" + std::string(kFormat) + "'");
    } else if (key == "width" || key == "height" || key == "tile_side") {
      need(1);
      const long long v = whole(values[0], number, key);
      const std::int64_t most = std::min<std::int64_t>(max_cells, INT_MAX);
      if (v < 1 || v > most) bad_index(at + key + " must be 1 to " + std::to_string(most));
      (key == "width" ? index.width : key == "height" ? index.height : index.tile_side) = static_cast<int>(v);
    } else if (key == "tiles") {
      need(2);
      const long long tx = whole(values[0], number, key), ty = whole(values[1], number, key);
      if (tx < 1 || ty < 1 || tx > INT_MAX || ty > INT_MAX) bad_index(at + "tiles must be positive whole numbers");
      index.tiles_x = static_cast<int>(tx);
      index.tiles_y = static_cast<int>(ty);
    } else if (key == "resolution") {
      need(1);
      const auto v = parse_number(values[0]);
      if (!v || *v <= 0.0) bad_index(at + "resolution must be a number > 0");
      index.resolution = *v;
    } else if (key == "origin") {
      need(3);
      for (int k = 0; k < 3; ++k) {
        const auto v = parse_number(values[static_cast<std::size_t>(k)]);
        if (!v) bad_index(at + "origin must be three finite numbers");
        index.origin[k] = *v;
      }
    } else if (key == "cells") {
      need(3);
      long long n[3];
      for (int k = 0; k < 3; ++k) {
        n[k] = whole(values[static_cast<std::size_t>(k)], number, key);
        if (n[k] < 0) bad_index(at + "cell counts must be >= 0");
      }
      index.counts = {n[0], n[1], n[2]};
    } else {
      bad_index(at + "unknown key '" + key + "'");
    }
  }
  for (const char* key : {"format", "width", "height", "resolution", "origin", "tile_side", "tiles", "cells"}) {
    if (std::find(seen.begin(), seen.end(), key) == seen.end()) bad_index(std::string("'") + key + "' is missing");
  }
  const std::int64_t cells = static_cast<std::int64_t>(index.width) * index.height;
  require_within_cell_limit(index.width, index.height, max_cells, "tiled map");
  if (index.tile_side < 16 || index.tile_side > 4096) bad_index("tile_side must be 16 to 4096");
  const int want_x = (index.width + index.tile_side - 1) / index.tile_side;
  const int want_y = (index.height + index.tile_side - 1) / index.tile_side;
  if (index.tiles_x != want_x || index.tiles_y != want_y) {
    bad_index("tiles " + std::to_string(index.tiles_x) + " " + std::to_string(index.tiles_y) + " do not cover " +
              std::to_string(index.width) + " x " + std::to_string(index.height) + " cells in tiles of " +
              std::to_string(index.tile_side) + " (that takes " + std::to_string(want_x) + " " + std::to_string(want_y) + ")");
  }
  if (index.counts.free + index.counts.occupied + index.counts.unknown != cells) {
    bad_index("the cell counts do not add up to width x height");
  }
  index.tiles.resize(static_cast<std::size_t>(want_x) * want_y);
  std::vector<bool> listed(index.tiles.size(), false);
  for (const TileLine& t : tile_lines) {
    const std::string at = "line " + std::to_string(t.line) + ": ";
    if (t.words.size() < 4 || t.words.size() > 5) bad_index(at + "expected 'tile X Y KIND [CRC]'");
    const long long tx = whole(t.words[1], t.line, "tile x"), ty = whole(t.words[2], t.line, "tile y");
    if (tx < 0 || ty < 0 || tx >= want_x || ty >= want_y) {
      bad_index(at + "tile " + t.words[1] + " " + t.words[2] + " is outside the " + std::to_string(want_x) + " x " +
                std::to_string(want_y) + " tiles");
    }
    const std::size_t k = static_cast<std::size_t>(ty) * want_x + static_cast<std::size_t>(tx);
    if (listed[k]) bad_index(at + "tile " + t.words[1] + " " + t.words[2] + " is listed twice");
    listed[k] = true;
    TileIndex::Tile& tile = index.tiles[k];
    const std::string& kind = t.words[3];
    if (kind == "free") tile.kind = TileIndex::Kind::Free;
    else if (kind == "occupied") tile.kind = TileIndex::Kind::Occupied;
    else if (kind == "unknown") tile.kind = TileIndex::Kind::Unknown;
    else if (kind == "image") tile.kind = TileIndex::Kind::Image;
    else bad_index(at + "a tile's kind must be free, occupied, unknown or image");
    if ((tile.kind == TileIndex::Kind::Image) != (t.words.size() == 5)) {
      bad_index(at + "an image tile, and only an image tile, ends with its file's CRC-32");
    }
    if (tile.kind == TileIndex::Kind::Image) {
      const std::string& hex = t.words[4];
      std::uint32_t crc = 0;
      const auto [end, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), crc, 16);
      if (hex.size() != 8 || ec != std::errc() || end != hex.data() + hex.size()) bad_index(at + "a CRC-32 is 8 hex digits");
      tile.crc = crc;
    }
  }
  for (std::size_t k = 0; k < listed.size(); ++k) {
    if (!listed[k]) {
      bad_index("tile " + std::to_string(k % want_x) + " " + std::to_string(k / want_x) + " is not listed");
    }
  }
  return index;
}

std::string tile_index_text(const TileIndex& index) {
  std::ostringstream out;
  out << "# A map as tiles: docs/map_formats.md\n"
      << "format: " << kFormat << "\nwidth: " << index.width << "\nheight: " << index.height
      << "\nresolution: " << number_text(index.resolution) << "\norigin: " << number_text(index.origin[0]) << " "
      << number_text(index.origin[1]) << " " << number_text(index.origin[2]) << "\ntile_side: " << index.tile_side
      << "\ntiles: " << index.tiles_x << " " << index.tiles_y << "\ncells: " << index.counts.free << " "
      << index.counts.occupied << " " << index.counts.unknown << "\n";
  char crc[16];
  for (std::size_t k = 0; k < index.tiles.size(); ++k) {
    const TileIndex::Tile& t = index.tiles[k];
    out << "tile " << k % static_cast<std::size_t>(index.tiles_x) << " " << k / static_cast<std::size_t>(index.tiles_x)
        << " " << kind_name(t.kind);
    if (t.kind == TileIndex::Kind::Image) {
      std::snprintf(crc, sizeof crc, "%08x", static_cast<unsigned>(t.crc));
      out << " " << crc;
    }
    out << "\n";
  }
  return out.str();
}

namespace {
void missing_tile(const std::string& dir, int tx, int ty) {
  throw EngineError(ErrorCode::NotFound, "tiled map: tile " + std::to_string(tx) + " " + std::to_string(ty) +
                                             " is in the index but its file '" + tile_file_path(dir, tx, ty) + "' is missing");
}
}  // namespace

TileIndex read_tile_index(const std::string& dir, std::int64_t max_cells) {
  TileIndex index = parse_tile_index(read_file(tile_index_path(dir), kMaxIndexBytes), max_cells);
  std::error_code ec;
  for (std::size_t k = 0; k < index.tiles.size(); ++k) {
    const int tx = static_cast<int>(k % static_cast<std::size_t>(index.tiles_x)), ty = static_cast<int>(k / static_cast<std::size_t>(index.tiles_x));
    if (index.tiles[k].kind == TileIndex::Kind::Image && !fs::is_regular_file(tile_file_path(dir, tx, ty), ec)) {
      missing_tile(dir, tx, ty);
    }
  }
  return index;
}

OccupancyGrid read_tile_directory(const std::string& dir, std::int64_t max_cells) {
  // The index without read_tile_index's look for each tile file: each is read below, and a
  // missing one named there.
  const TileIndex index = parse_tile_index(read_file(tile_index_path(dir), kMaxIndexBytes), max_cells);
  OccupancyGrid grid(index.width, index.height, index.resolution, {index.origin[0], index.origin[1]},
                     CellState::Occupied, max_cells);
  grid.set_origin_yaw(index.origin[2]);
  RosMapInfo info;  // map_saver's pixels, read by map_server's rule
  info.resolution = index.resolution;
  const std::int64_t tile_cells = static_cast<std::int64_t>(index.tile_side) * index.tile_side;
  for (int ty = 0; ty < index.tiles_y; ++ty) {
    for (int tx = 0; tx < index.tiles_x; ++tx) {
      const TileIndex::Tile& t = index.tiles[static_cast<std::size_t>(ty) * index.tiles_x + tx];
      const TileBox b = box_of(index, tx, ty);
      const std::string name = "tile " + std::to_string(tx) + " " + std::to_string(ty);
      if (t.kind != TileIndex::Kind::Image) {
        grid.fill({b.x0, b.y0, b.x0 + b.w - 1, b.y0 + b.h - 1}, state_of_kind(t.kind));
        continue;
      }
      const std::string path = tile_file_path(dir, tx, ty);
      std::string bytes;
      try {
        bytes = read_file(path, static_cast<std::uint64_t>(tile_cells) * 2 + 65536);
      } catch (const EngineError& e) {
        if (e.code() != ErrorCode::NotFound) throw;
        missing_tile(dir, tx, ty);
      }
      if (crc_of(bytes) != t.crc) {
        throw EngineError(ErrorCode::InvalidFormat, "tiled map: " + name + "'s file '" + path + "' does not match the index (CRC-32)");
      }
      const OccupancyGrid tile = ros_map_from_image_bytes(bytes, path, info, tile_cells);
      if (tile.width() != b.w || tile.height() != b.h) {
        throw EngineError(ErrorCode::InvalidFormat, "tiled map: " + name + " is " + std::to_string(tile.width()) + " x " +
                                                        std::to_string(tile.height()) + " cells; the index needs " +
                                                        std::to_string(b.w) + " x " + std::to_string(b.h));
      }
      for (int y = 0; y < b.h; ++y) {
        for (int x = 0; x < b.w; ++x) grid.set({b.x0 + x, b.y0 + y}, tile.at({x, y}));
      }
    }
  }
  grid.compact();
  if (grid.counts() != index.counts) {
    throw EngineError(ErrorCode::InvalidFormat, "tiled map '" + dir + "': its tiles hold other cell counts than the index's");
  }
  return grid;
}

namespace {

// Writes a tile directory from the map's rows, the top row first (as an image holds them),
// a band of tile_side rows at a time, into a temporary directory beside dir that commit()
// renames into place; gone with the writer unless committed.
class TileWriter {
 public:
  TileWriter(const std::string& dir_path, int width, int height, double resolution, Point2 origin, double yaw, int tile_side)
      : dir_(fs::path(dir_path).lexically_normal()) {
    require_argument(tile_side >= 16 && tile_side <= 4096, "tile side must be 16 to 4096 cells");
    require_argument(dir_.extension() == ".tiles", "a tile directory's name must end in .tiles");
    require_argument(width > 0 && height > 0, "a tiled map needs cells");
    index_.width = width;
    index_.height = height;
    index_.resolution = resolution;
    index_.origin[0] = origin.x;
    index_.origin[1] = origin.y;
    index_.origin[2] = yaw;
    index_.tile_side = tile_side;
    index_.tiles_x = (width + tile_side - 1) / tile_side;
    index_.tiles_y = (height + tile_side - 1) / tile_side;
    index_.tiles.resize(static_cast<std::size_t>(index_.tiles_x) * index_.tiles_y);
    std::random_device rd;
    tmp_ = dir_.string() + ".tmp-" + writer_tag() + "-" + std::to_string(rd());
    std::error_code ec;
    fs::create_directories(tmp_, ec);
    if (ec) throw EngineError(ErrorCode::IoError, "cannot create '" + tmp_.string() + "': " + ec.message());
    next_y_ = height - 1;
    start_band();
  }
  ~TileWriter() {
    std::error_code ec;
    if (!committed_) fs::remove_all(tmp_, ec);
  }
  TileWriter(const TileWriter&) = delete;
  TileWriter& operator=(const TileWriter&) = delete;

  // The next row down (grid row height - 1 first): width cells.
  void add_row(const CellState* row) {
    require_argument(next_y_ >= 0, "a tiled map has no rows below its last");
    const auto w = static_cast<std::size_t>(index_.width);
    std::copy(row, row + w, band_.begin() + static_cast<std::ptrdiff_t>(rows_in_band_ * w));
    index_.counts.add({row, w});
    --next_y_;
    if (++rows_in_band_ == band_rows_) {
      write_band();
      if (next_y_ >= 0) start_band();
    }
  }

  // Writes the index and renames the directory into place; an old one there is swapped
  // with it in one step (renameat2's RENAME_EXCHANGE), then removed under the temporary name.
  TileIndex commit() {
    require_argument(next_y_ < 0, "a tiled map's rows are not all written");
    write_file_atomically(tile_index_path(tmp_.string()), tile_index_text(index_));
    std::error_code ec;
    const bool replacing = fs::exists(dir_, ec);
    const int swapped = replacing ? ::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE)
                                  : ::rename(tmp_.c_str(), dir_.c_str());
    if (swapped != 0) {
      throw EngineError(ErrorCode::IoError, "cannot rename '" + tmp_.string() + "' to '" + dir_.string() + "': " + std::strerror(errno));
    }
    if (!replacing) committed_ = true;  // else tmp_ now holds the old map, which the destructor removes
    return index_;
  }

 private:
  // The tile row holding next_y_: its rows from the top, tile_side of them or what is left.
  void start_band() {
    band_ty_ = next_y_ / index_.tile_side;
    band_rows_ = static_cast<std::size_t>(next_y_ + 1 - band_ty_ * index_.tile_side);
    band_.resize(band_rows_ * static_cast<std::size_t>(index_.width));
    rows_in_band_ = 0;
  }

  void write_band() {
    const auto w = static_cast<std::size_t>(index_.width);
    const int side = index_.tile_side;
    for (int tx = 0; tx < index_.tiles_x; ++tx) {
      const std::size_t x0 = static_cast<std::size_t>(tx) * side;
      const std::size_t tw = std::min<std::size_t>(side, w - x0);
      TileIndex::Tile& t = index_.tiles[static_cast<std::size_t>(band_ty_) * index_.tiles_x + tx];
      const CellState first = band_[x0];
      bool mixed = false;
      for (std::size_t j = 0; j < band_rows_ && !mixed; ++j) {
        const CellState* row = band_.data() + j * w + x0;
        mixed = std::any_of(row, row + tw, [first](CellState c) { return c != first; });
      }
      if (!mixed) {
        t.kind = kind_of_state(first);
        continue;
      }
      pixels_.resize(tw * band_rows_);
      for (std::size_t j = 0; j < band_rows_; ++j) {  // the band's rows are top first, as a PNG's
        for (std::size_t x = 0; x < tw; ++x) pixels_[j * tw + x] = map_saver_value(band_[j * w + x0 + x]);
      }
      const std::string png = png_bytes(pixels_.data(), static_cast<int>(tw), static_cast<int>(band_rows_));
      t.kind = TileIndex::Kind::Image;
      t.crc = crc_of(png);
      write_file_atomically(tile_file_path(tmp_.string(), tx, band_ty_), png);
    }
  }

  fs::path dir_, tmp_;
  TileIndex index_;
  int next_y_ = 0;
  int band_ty_ = 0;
  std::size_t band_rows_ = 0, rows_in_band_ = 0;
  std::vector<CellState> band_;
  std::vector<std::uint8_t> pixels_;
  bool committed_ = false;
};

}  // namespace

TileIndex write_tile_directory(const OccupancyGrid& grid, const std::string& dir, int tile_side) {
  TileWriter writer(dir, grid.width(), grid.height(), grid.resolution(), grid.origin(), grid.origin_yaw(), tile_side);
  std::vector<CellState> row(static_cast<std::size_t>(grid.width()));
  for (int y = grid.height() - 1; y >= 0; --y) {
    grid.copy_row(y, 0, grid.width(), row.data());
    writer.add_row(row.data());
  }
  return writer.commit();
}

TileIndex ros_image_to_tile_directory(const std::string& image_path, const RosMapInfo& info, const std::string& dir,
                                      std::int64_t max_cells, int tile_side) {
  MapImageRows image(image_path);
  const std::int64_t w = image.width(), h = image.height();
  require_within_cell_limit(w, h, max_cells, "map image");
  require_argument(std::isfinite(info.resolution) && info.resolution > 0.0, "a map's resolution must be > 0");
  TileWriter writer(dir, image.width(), image.height(), info.resolution, {info.origin[0], info.origin[1]}, info.origin[2], tile_side);
  const RosCellRule rule(info);
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(w) * image.channels()), grey(static_cast<std::size_t>(w));
  std::vector<CellState> row(static_cast<std::size_t>(w));
  for (std::int64_t j = 0; j < h; ++j) {  // image row 0 is the map's top row
    try {
      image.read_row(pixels.data());
    } catch (const EngineError& e) {
      throw EngineError(e.code(), "map image '" + image_path + "' " + e.what());
    }
    const std::uint8_t* g = pixels.data();
    if (image.channels() > 1) {
      grey_pixels(pixels.data(), grey.size(), image.channels(), grey.data());
      g = grey.data();
    }
    for (std::size_t x = 0; x < row.size(); ++x) row[x] = rule.state(g[x]);
    writer.add_row(row.data());
  }
  return writer.commit();
}

}  // namespace drift
