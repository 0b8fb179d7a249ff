// The ROS map reader: the YAML and the image it names. The input is the YAML text, a NUL
// byte, then the image file's bytes (PNG or PGM; the YAML names map.png or map.pgm). The
// text before the NUL is also read as a tile directory's index (tile_directory.hpp), and the
// image a row at a time (MapImageRows), as a large upload is.
#include <cstring>
#include <vector>

#include "engine/core/engine_error.hpp"
#include "engine/grid/map_image.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/grid/tile_directory.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in = drift::fuzz::text_of(data, size);
  const std::size_t cut = in.find('\0');
  const std::string_view yaml = in.substr(0, cut);
  const std::string_view image = cut == std::string_view::npos ? std::string_view{} : in.substr(cut + 1);
  drift::fuzz::scratch_file("map.png", image);
  drift::fuzz::scratch_file("map.pgm", image);
  const std::string path = drift::fuzz::scratch_file("map.yaml", yaml);
  try {
    (void)drift::parse_tile_index(std::string(yaml), 4'000'000);
  } catch (const drift::EngineError&) {
  }
  try {
    drift::MapImageRows rows(drift::fuzz::scratch_file("rows.img", image));
    if (static_cast<std::int64_t>(rows.width()) * rows.height() <= 4'000'000) {
      std::vector<std::uint8_t> row(static_cast<std::size_t>(rows.width()) * rows.channels());
      for (int y = 0; y < rows.height(); ++y) rows.read_row(row.data());
    }
  } catch (const drift::EngineError&) {
  }
  try {
    (void)drift::parse_ros_map_yaml(std::string(yaml));
    (void)drift::read_ros_map(path, 4'000'000);
  } catch (const drift::EngineError&) {
  }
  return 0;
}
