#pragma once
// MapStore: the maps the server knows. Bundled maps (maps/, read-only) and uploaded or
// imported ones (<data-dir>/maps/, which survive a restart): ROS maps (<id>.yaml and its
// image) and tile directories (<id>.tiles/, for whole-mine maps; listed from their index
// alone, read when first planned on). Maps over the cell limit are refused. A map is committed when its
// YAML is renamed into place, after its metadata and image: a crash at any moment leaves
// either the whole map or nothing visible, and the start-up scan removes the leftovers.
// Loaded PlanningMaps are cached (a few, least recently used first out). Thread-safe.
//
// Several servers may share one data dir (replicas): each sees the others' maps within a
// quarter of a second (the folder's change time is checked at most that often, on use),
// a new id is claimed by creating <id>.lock exclusively (so of two writers of one id one
// wins, the other gets 409), and the start-up clean-up leaves alone whatever is younger
// than kLeftoverAge: it may be another replica's write in progress.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engine/global/planning_map.hpp"
#include "engine/global/corridor_search.hpp"
#include "engine/grid/roadway_graph.hpp"
#include "engine/grid/map_tiles.hpp"
#include "engine/grid/occupancy_grid.hpp"
#include "engine/grid/tile_directory.hpp"
#include "server/app/derived_cache.hpp"

namespace drift::app {

struct MapInfo {
  std::string id;
  int width = 0, height = 0;
  double resolution = 0.0;
  Point2 origin;
  std::string source;   // "bundled", "upload" or "cloud"
  std::string created;  // ISO 8601 UTC
  bool read_only = false;
  std::int64_t free_cells = 0, occupied_cells = 0, unknown_cells = 0;
};

// An id is 1-64 characters of [A-Za-z0-9_-], starting with a letter or digit: never a path.
bool valid_map_id(const std::string& id);

class MapStore {
 public:
  // Scans both folders; creates <data_dir>/maps and <data_dir>/incoming. Throws
  // EngineError(IoError) when the data dir cannot be made.
  MapStore(std::filesystem::path bundled_dir, std::filesystem::path data_dir, std::size_t cache_entries = 6,
           std::int64_t max_cells = kDefaultMaxCells, std::int64_t tile_maps_over_cells = kDefaultTileMapsOverCells);
  std::int64_t max_cells() const { return max_cells_; }  // the largest map it takes [cells]
  // Whether a new map of width x height cells is stored as a tile directory.
  bool stores_as_tiles(std::int64_t width, std::int64_t height) const { return !within_cell_limit(width, height, tile_maps_over_); }

  std::vector<MapInfo> list() const;
  // These throw ApiError: 400 for a bad id, 404 for an unknown one.
  MapInfo info(const std::string& id) const;
  OccupancyGrid grid(const std::string& id) const;  // read from disk
  // The grid as loaded, from the cached planning map (built on first use).
  std::shared_ptr<const PlanningMap> default_planning_map(const std::string& id);
  // The planning map for a footprint and margin (a few are cached, least recently used out).
  std::shared_ptr<const PlanningMap> planning_map(const std::string& id, const PlanningMapParams& params);
  // The map's roadway graph, from its default planning map's grid and clearance, kept while
  // that planning map is. Throws as require_ready does.
  std::shared_ptr<const RoadwayGraph> roadway_graph(const std::string& id);
  // Hierarchical routing on a planning map of this map (its graph, its grid, clearance and
  // width penalty), kept while that planning map is; valid while the caller holds `map`.
  std::shared_ptr<const CorridorSearch> corridor_search(const std::string& id, const std::shared_ptr<const PlanningMap>& map);
  // The map's image as view tiles (MapTiles), kept while its default planning map is.
  // Throws as require_ready does.
  std::shared_ptr<const MapTiles> tiles(const std::string& id);
  // Throws ApiError 409 while an import (here or on another replica) is still writing the
  // map, else 400 or 404 as info() does.
  void require_ready(const std::string& id) const;

  // Reserves a new id (409 when taken or being written) until commit or release.
  void reserve(const std::string& id);
  void release(const std::string& id);
  // Writes a reserved map atomically (as a ROS map, or over the tiling size as a tile
  // directory) and makes it visible.
  MapInfo commit(const std::string& id, const OccupancyGrid& grid, const std::string& source);
  // The same for a map too large to hold: `write` writes it as a tile directory at the path it
  // is given (renamed into place whole, as write_tile_directory does) and returns its index.
  MapInfo commit_tiles(const std::string& id, const std::string& source,
                       const std::function<TileIndex(const std::string& dir)>& write);
  void remove(const std::string& id);  // 403 for a bundled map

  // Where uploads are streamed before they become maps; leftovers go at start-up.
  std::filesystem::path incoming_dir() const { return data_dir_ / "incoming"; }
  const std::filesystem::path& data_dir() const { return data_dir_; }

  // A temporary file, a half upload or an uncommitted map file older than this is a
  // leftover of a crash; a younger one may be another replica's write in progress.
  static constexpr std::chrono::seconds kLeftoverAge{600};

 private:
  struct Entry {
    MapInfo info;
    std::filesystem::path file;  // <id>.yaml or <id>.tiles
  };
  void scan(const std::filesystem::path& dir, bool bundled, bool quiet = false) const;  // caller holds mutex_
  // Writes the metadata, then the map (`write`, the commit point: the metadata goes again if
  // it throws), then makes e visible under the reserved id.
  MapInfo publish(const std::string& id, Entry& e, const std::string& source, const std::function<void()>& write);
  void remove_leftovers();
  // Picks up maps other replicas added or deleted; caller holds mutex_.
  void refresh() const;
  const Entry& entry(const std::string& id) const;  // caller holds mutex_; refreshes first
  std::filesystem::path lock_path(const std::string& id) const { return data_dir_ / "maps" / (id + ".lock"); }

  std::filesystem::path bundled_dir_, data_dir_;
  std::size_t cache_entries_;
  std::int64_t max_cells_;
  std::int64_t tile_maps_over_;
  mutable std::mutex mutex_;
  // Mutable: a refresh from the shared folder is a read of it.
  mutable std::map<std::string, Entry> maps_;
  mutable std::filesystem::file_time_type dir_stamp_{};
  mutable std::chrono::steady_clock::time_point next_check_{};
  std::set<std::string> reserved_;
  // Planning maps by id, footprint and margin, most recently used first.
  struct CacheEntry {
    std::string id;
    std::shared_ptr<const PlanningMap> map;
  };
  mutable std::list<CacheEntry> cache_;
  DerivedCache<RoadwayGraph> graphs_;
  DerivedCache<CorridorSearch> corridors_;
  DerivedCache<MapTiles> tiles_;
};

}  // namespace drift::app
