#include "server/app/map_json.hpp"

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
          {"cells", {{"free", m.free_cells}, {"occupied", m.occupied_cells}, {"unknown", m.unknown_cells}}}};
}

}  // namespace drift::app
