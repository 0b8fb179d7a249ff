#pragma once
// JSON for the map store's descriptions.
#include <nlohmann/json.hpp>

#include "server/app/map_store.hpp"

namespace drift::app {

nlohmann::json to_json(const MapInfo& m);

}  // namespace drift::app
