#pragma once
// ROS map_server files: a YAML description plus a PGM or PNG image (trinary mode).
//
// Reading follows map_server: occ = (255 - v) / 255, or v / 255 with `negate: 1`;
// occ > occupied_thresh is occupied, occ < free_thresh is free, anything else unknown.
// Image row 0 is the top of the map, so grid row H-1-j holds image row j.
// Writing follows map_saver: 254 free, 0 occupied, 205 unknown, thresholds 0.65 / 0.196.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/grid/occupancy_grid.hpp"

namespace drift {

struct RosMapInfo {
  std::string image;  // path as written in the YAML
  double resolution = 0.0;         // [m/cell]
  double origin[3] = {0, 0, 0};    // [m, m, rad]
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";
};

// Parses the YAML text of a map description; throws EngineError(InvalidFormat) naming the
// offending key or line.
RosMapInfo parse_ros_map_yaml(const std::string& text);

// Loads the YAML file and the image it names (relative to the YAML's folder).
// Throws EngineError: NotFound, InvalidFormat, InvalidArgument or TooLarge.
OccupancyGrid read_ros_map(const std::string& yaml_path, std::int64_t max_cells = kDefaultMaxCells);

// Loads an image file as a map with its description (what read_ros_map does once it has
// the YAML; info.image is not used). Throws as read_ros_map does.
OccupancyGrid read_ros_map_image(const std::string& image_path, const RosMapInfo& info,
                                 std::int64_t max_cells = kDefaultMaxCells);
// The same for the image file's bytes (image_path names it in errors).
OccupancyGrid ros_map_from_image_bytes(const std::string& bytes, const std::string& image_path,
                                       const RosMapInfo& info, std::int64_t max_cells = kDefaultMaxCells);

// The description map_saver writes for a grid whose image is `image`; and the YAML text of a
// description, the one writer of map YAML (shortest round-trip numbers).
RosMapInfo ros_map_info_of(const OccupancyGrid& grid, const std::string& image);
std::string ros_map_yaml(const RosMapInfo& info);

// map_server's rule for a grey pixel (above), taken once per value for a description.
class RosCellRule {
 public:
  explicit RosCellRule(const RosMapInfo& info);
  CellState state(std::uint8_t grey) const { return state_of_[grey]; }

 private:
  CellState state_of_[256];
};

// map_server's grey of each pixel of a colour image: the mean of its colour channels (alpha
// is not a colour); channels 1-4, count pixels.
void grey_pixels(const std::uint8_t* pixels, std::size_t count, int channels, std::uint8_t* grey);

// Builds a grid from decoded 8-bit image bytes (row 0 = top) and the description.
OccupancyGrid grid_from_ros_image(const std::uint8_t* pixels, int width, int height,
                                  const RosMapInfo& info,
                                  std::int64_t max_cells = kDefaultMaxCells);

// map_saver's pixel for a cell: 254 free, 0 occupied, 205 unknown.
constexpr std::uint8_t map_saver_value(CellState s) {
  return s == CellState::Free ? 254 : (s == CellState::Occupied ? 0 : 205);
}

// map_saver's pixels for the grid, row 0 at the top (width x height bytes).
std::vector<std::uint8_t> ros_map_pixels(const OccupancyGrid& grid);

// The image bytes map_saver would write for the grid: ".pgm" or ".png".
std::string ros_map_image_bytes(const OccupancyGrid& grid, const std::string& image_ext);

// Writes YAML + image next to each other; the image format follows image_ext (".pgm" or
// ".png"). Each file is written to a temporary name and renamed into place.
void write_ros_map(const OccupancyGrid& grid, const std::string& yaml_path,
                   const std::string& image_ext = ".pgm");

}  // namespace drift
