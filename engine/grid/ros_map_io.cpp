#include "engine/core/number_text.hpp"
#include "engine/grid/ros_map_io.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "engine/grid/map_image.hpp"

namespace drift {

namespace {

constexpr std::uint64_t kMaxYamlBytes = 64 * 1024;

[[noreturn]] void bad_yaml(const std::string& what) {
  throw EngineError(ErrorCode::InvalidFormat, "map YAML: " + what);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) {
    return s.substr(1, s.size() - 2);
  }
  return s;
}

// Strips a comment that starts with '#' outside quotes.
std::string strip_comment(const std::string& line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      return line.substr(0, i);
    }
  }
  return line;
}

double yaml_number(const std::string& key, const std::string& text) {
  const std::string t = trim(unquote(trim(text)));
  if (t.empty()) bad_yaml("'" + key + "' has no value");
  const std::optional<double> v = parse_number(t);
  if (!v) bad_yaml("'" + key + "' is not a number (or not a finite one): '" + t + "'");
  return *v;
}

void parse_origin(const std::string& text, double out[3]) {
  const std::string t = trim(text);
  if (t.size() < 2 || t.front() != '[' || t.back() != ']') {
    bad_yaml("'origin' must be a list [x, y, yaw], got '" + t + "'");
  }
  std::stringstream items(t.substr(1, t.size() - 2));
  std::string item;
  int n = 0;
  while (std::getline(items, item, ',')) {
    if (n == 3) bad_yaml("'origin' has more than three values");
    out[n++] = yaml_number("origin", item);
  }
  if (n != 3) bad_yaml("'origin' needs three values [x, y, yaw]");
}

CellState trinary(std::uint8_t value, const RosMapInfo& info) {
  const double occ = info.negate ? value / 255.0 : (255.0 - value) / 255.0;
  if (occ > info.occupied_thresh) return CellState::Occupied;
  if (occ < info.free_thresh) return CellState::Free;
  return CellState::Unknown;
}

}  // namespace

RosMapInfo parse_ros_map_yaml(const std::string& text) {
  RosMapInfo info;
  bool has_image = false, has_resolution = false, has_origin = false;
  std::stringstream lines(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(lines, raw)) {
    ++line_no;
    const std::string line = trim(strip_comment(raw));
    if (line.empty() || line == "---") continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      bad_yaml("line " + std::to_string(line_no) + " is not 'key: value'");
    }
    const std::string key = trim(line.substr(0, colon));
    const std::string value = trim(line.substr(colon + 1));
    if (key == "image") {
      info.image = unquote(value);
      if (info.image.empty()) bad_yaml("'image' is empty");
      has_image = true;
    } else if (key == "resolution") {
      info.resolution = yaml_number(key, value);
      has_resolution = true;
    } else if (key == "origin") {
      parse_origin(value, info.origin);
      has_origin = true;
    } else if (key == "negate") {
      const std::string v = unquote(value);
      if (v == "0" || v == "false") info.negate = false;
      else if (v == "1" || v == "true") info.negate = true;
      else bad_yaml("'negate' must be 0 or 1, got '" + v + "'");
    } else if (key == "occupied_thresh") {
      info.occupied_thresh = yaml_number(key, value);
    } else if (key == "free_thresh") {
      info.free_thresh = yaml_number(key, value);
    } else if (key == "mode") {
      info.mode = unquote(value);
    }
    // Other keys (ROS tolerates extras) are ignored.
  }
  if (!has_image) bad_yaml("missing 'image'");
  if (!has_resolution) bad_yaml("missing 'resolution'");
  if (!has_origin) bad_yaml("missing 'origin'");
  if (info.resolution <= 0.0) bad_yaml("'resolution' must be > 0 [m/cell]");
  if (info.mode != "trinary" && info.mode != "scale") {
    bad_yaml("mode '" + info.mode + "' is not supported (trinary or scale)");
  }
  if (info.free_thresh < 0.0 || info.occupied_thresh > 1.0 || info.free_thresh > info.occupied_thresh) {
    bad_yaml("thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1");
  }
  return info;
}

OccupancyGrid grid_from_ros_image(const std::uint8_t* pixels, int width, int height,
                                  const RosMapInfo& info, std::int64_t max_cells) {
  OccupancyGrid grid(width, height, info.resolution, {info.origin[0], info.origin[1]},
                     CellState::Unknown, max_cells);
  grid.set_origin_yaw(info.origin[2]);
  const RosCellRule rule(info);
  for (int j = 0; j < height; ++j) {
    const std::uint8_t* row = pixels + static_cast<std::size_t>(j) * width;
    for (int x = 0; x < width; ++x) grid.set({x, height - 1 - j}, rule.state(row[x]));
  }
  grid.compact();
  return grid;
}

RosCellRule::RosCellRule(const RosMapInfo& info) {
  for (int v = 0; v < 256; ++v) state_of_[v] = trinary(static_cast<std::uint8_t>(v), info);
}

void grey_pixels(const std::uint8_t* pixels, std::size_t count, int channels, std::uint8_t* grey) {
  // map_server averages the colour channels of a colour image (alpha is not a colour).
  const int colour = channels == 4 ? 3 : (channels == 2 ? 1 : channels);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* src = pixels + i * static_cast<std::size_t>(channels);
    int sum = 0;
    for (int c = 0; c < colour; ++c) sum += src[c];
    grey[i] = static_cast<std::uint8_t>(sum / colour);
  }
}

OccupancyGrid read_ros_map(const std::string& yaml_path, std::int64_t max_cells) {
  const RosMapInfo info = parse_ros_map_yaml(read_file(yaml_path, kMaxYamlBytes));
  std::filesystem::path image_path(info.image);
  if (image_path.is_relative()) image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  return read_ros_map_image(image_path.string(), info, max_cells);
}

OccupancyGrid read_ros_map_image(const std::string& image_file, const RosMapInfo& info, std::int64_t max_cells) {
  // A PNG/PGM compresses at best ~1000:1 for a map; allow that much above the cell limit.
  return ros_map_from_image_bytes(read_file(image_file, static_cast<std::uint64_t>(max_cells) + 4096), image_file,
                                  info, max_cells);
}

OccupancyGrid ros_map_from_image_bytes(const std::string& bytes, const std::string& image_file,
                                       const RosMapInfo& info, std::int64_t max_cells) {
  const std::filesystem::path image_path(image_file);
  std::int64_t w = 0, h = 0;
  if (!sniff_image_size(bytes, w, h)) {
    throw EngineError(ErrorCode::InvalidFormat,
                      "map image '" + image_path.string() + "' is not a PGM or PNG file");
  }
  if (w <= 0 || h <= 0) {
    throw EngineError(ErrorCode::InvalidFormat, "map image '" + image_path.string() + "' has no pixels");
  }
  require_within_cell_limit(w, h, max_cells, "map image");
  MapImage img;
  try {
    img = decode_map_image(bytes);
  } catch (const EngineError& e) {
    throw EngineError(e.code(), "map image '" + image_path.string() + "' " + e.what());
  }
  if (img.width != w || img.height != h) {
    throw EngineError(ErrorCode::InvalidFormat, "map image '" + image_path.string() + "' is truncated or corrupt");
  }
  if (img.channels == 1) return grid_from_ros_image(img.pixels.data(), img.width, img.height, info, max_cells);
  std::vector<std::uint8_t> gray(static_cast<std::size_t>(w * h));
  grey_pixels(img.pixels.data(), gray.size(), img.channels, gray.data());
  return grid_from_ros_image(gray.data(), img.width, img.height, info, max_cells);
}

std::vector<std::uint8_t> ros_map_pixels(const OccupancyGrid& grid) {
  const int w = grid.width(), h = grid.height();
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(grid.cell_count()));
  std::vector<CellState> row(static_cast<std::size_t>(w));
  for (int j = 0; j < h; ++j) {
    grid.copy_row(h - 1 - j, 0, w, row.data());
    for (int x = 0; x < w; ++x) pixels[static_cast<std::size_t>(j) * w + x] = map_saver_value(row[static_cast<std::size_t>(x)]);
  }
  return pixels;
}

std::string ros_map_image_bytes(const OccupancyGrid& grid, const std::string& image_ext) {
  if (image_ext != ".pgm" && image_ext != ".png") {
    throw EngineError(ErrorCode::InvalidArgument, "map image must be .pgm or .png");
  }
  const std::vector<std::uint8_t> pixels = ros_map_pixels(grid);
  if (image_ext == ".png") return png_bytes(pixels.data(), grid.width(), grid.height());
  std::string pgm = "P5\n" + std::to_string(grid.width()) + " " + std::to_string(grid.height()) + "\n255\n";
  pgm.append(reinterpret_cast<const char*>(pixels.data()), pixels.size());
  return pgm;
}

RosMapInfo ros_map_info_of(const OccupancyGrid& grid, const std::string& image) {
  RosMapInfo info;
  info.image = image;
  info.resolution = grid.resolution();
  info.origin[0] = grid.origin().x;
  info.origin[1] = grid.origin().y;
  info.origin[2] = grid.origin_yaw();
  return info;
}

std::string ros_map_yaml(const RosMapInfo& info) {
  return "image: " + info.image + "\nmode: " + info.mode + "\nresolution: " + number_text(info.resolution) +
         "\norigin: [" + number_text(info.origin[0]) + ", " + number_text(info.origin[1]) + ", " +
         number_text(info.origin[2]) + "]\nnegate: " + (info.negate ? "1" : "0") +
         "\noccupied_thresh: " + number_text(info.occupied_thresh) + "\nfree_thresh: " + number_text(info.free_thresh) + "\n";
}

void write_ros_map(const OccupancyGrid& grid, const std::string& yaml_path, const std::string& image_ext) {
  const std::string image_bytes = ros_map_image_bytes(grid, image_ext);
  const std::filesystem::path yaml(yaml_path);
  const std::filesystem::path image = std::filesystem::path(yaml).replace_extension(image_ext);
  // The image first: a YAML that exists always names a complete image.
  write_file_atomically(image.string(), image_bytes);
  write_file_atomically(yaml.string(), ros_map_yaml(ros_map_info_of(grid, image.filename().string())));
}

}  // namespace drift
