#pragma once
// The bundled maps' files (maps/, DRIFT_MAPS_DIR), as the tests open and upload them.
#include <string>

#include "engine/core/file_io.hpp"

namespace drift::test {

inline std::string bundled_map_file(const std::string& name) { return std::string(DRIFT_MAPS_DIR) + "/" + name; }
// The demo map's YAML, as the CLI opens it.
inline const std::string kDemoYaml = bundled_map_file("demo.yaml");
// The demo map's image, as an upload's body.
inline std::string demo_png() { return read_file(bundled_map_file("demo.png"), 1 << 24); }
// The demo cloud (a PCD), as an import's body.
inline std::string demo_cloud() { return read_file(bundled_map_file("demo_cloud.pcd"), 1 << 26); }

}  // namespace drift::test
