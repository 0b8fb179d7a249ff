#include "server/app/map_json.hpp"

#include "engine/grid/map_tiles.hpp"

namespace drift::app {

nlohmann::json to_json(const MapInfo& m) {
  return {{"id", m.id},
          {"width", m.width},
          {"height", m.height},
          {"resolution", m.resolution},
          {"origin", {m.origin.x, m.origin.y}},
          {"size_m", {m.width * m.resolution, m.height * m.resolution}},
          {"source", m.source},
          {"created", m.created},
          {"read_only", m.read_only},
          {"cells", {{"free", m.free_cells}, {"occupied", m.occupied_cells}, {"unknown", m.unknown_cells}}},
          // /tiles/{z}/{x}/{y}.png: levels 0 (the whole map in one tile) to levels - 1 (a pixel a cell).
          {"tiles", {{"size", MapTiles::kTileSize}, {"levels", MapTiles::level_count(m.width, m.height)}}}};
}

}  // namespace drift::app
