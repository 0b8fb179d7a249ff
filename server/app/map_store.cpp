#include "server/app/map_store.hpp"

#include <chrono>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "engine/grid/map_file.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/grid/tile_directory.hpp"
#include "server/app/api_error.hpp"
#include "server/app/utc_time.hpp"

namespace drift::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string iso_of(const fs::file_time_type& ft) {
  const auto sys = std::chrono::time_point_cast<std::chrono::system_clock::duration>(
      ft - fs::file_time_type::clock::now() + std::chrono::system_clock::now());
  return iso_utc(std::chrono::system_clock::to_time_t(sys));
}

fs::path meta_path(const fs::path& map) { return fs::path(map).replace_extension(".meta.json"); }

// A map's file in a maps folder: <id>.yaml, or the tile directory <id>.tiles.
bool is_map_file(const fs::path& p) { return p.extension() == ".yaml" || p.extension() == ".tiles"; }

// The one rule for what is left over, not work in progress: its writer is known to be gone
// (this host, its process ended), or it is older than kLeftoverAge.
bool is_leftover(const fs::path& p, const std::string& writer, std::chrono::seconds max_age) {
  if (!writer.empty() && writer_gone(writer)) return true;
  std::error_code ec;
  const auto t = fs::last_write_time(p, ec);
  return !ec && fs::file_time_type::clock::now() - t > max_age;
}

// Who holds a claim (<id>.lock): its writer tag, or empty when it cannot be read.
std::string claim_holder(const fs::path& lock) {
  try {
    return read_file(lock.string(), 256);
  } catch (const std::exception&) {
    return "";
  }
}

MapInfo describe(const std::string& id, int width, int height, double resolution, Point2 origin,
                 const OccupancyGrid::StateCounts& n) {
  MapInfo m;
  m.id = id;
  m.width = width;
  m.height = height;
  m.resolution = resolution;
  m.origin = origin;
  m.free_cells = n.free;
  m.occupied_cells = n.occupied;
  m.unknown_cells = n.unknown;
  return m;
}

MapInfo describe(const std::string& id, const OccupancyGrid& g) {
  return describe(id, g.width(), g.height(), g.resolution(), g.origin(), g.counts());
}

// A map on disk, described without reading a tile directory's tiles.
MapInfo describe(const std::string& id, const fs::path& file, std::int64_t max_cells) {
  if (file.extension() != ".tiles") return describe(id, read_map_file(file.string(), max_cells));
  const TileIndex t = read_tile_index(file.string(), max_cells);
  return describe(id, t.width, t.height, t.resolution, {t.origin[0], t.origin[1]}, t.counts);
}

}  // namespace

bool valid_map_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (std::size_t i = 0; i < id.size(); ++i) {
    const char c = id[i];
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!alnum && (i == 0 || (c != '_' && c != '-'))) return false;
  }
  return true;
}

MapStore::MapStore(fs::path bundled_dir, fs::path data_dir, std::size_t cache_entries, std::int64_t max_cells,
                   std::int64_t tile_maps_over_cells)
    : bundled_dir_(std::move(bundled_dir)),
      data_dir_(std::move(data_dir)),
      cache_entries_(cache_entries),
      max_cells_(max_cells),
      tile_maps_over_(tile_maps_over_cells) {
  std::error_code ec;
  fs::create_directories(data_dir_ / "maps", ec);
  if (!ec) fs::create_directories(incoming_dir(), ec);
  if (ec) throw EngineError(ErrorCode::IoError, "cannot create the data dir '" + data_dir_.string() + "': " + ec.message());
  remove_leftovers();
  if (fs::is_directory(bundled_dir_)) scan(bundled_dir_, true);
  dir_stamp_ = fs::last_write_time(data_dir_ / "maps", ec);
  scan(data_dir_ / "maps", false);
}

// Leftovers of a crash: half uploads, temporary files, claims (.lock) and the files of a map
// whose YAML was never renamed into place. Only a dead writer's (this host, its process
// gone) or old ones: the rest may be another replica's work in progress.
void MapStore::remove_leftovers() {
  std::error_code ec;
  auto leftover = [](const fs::path& p, const std::string& writer) { return is_leftover(p, writer, kLeftoverAge); };
  for (const auto& e : fs::directory_iterator(incoming_dir(), ec)) {
    if (leftover(e.path(), writer_in_name(e.path().filename().string()))) fs::remove_all(e.path(), ec);
  }
  const fs::path maps = data_dir_ / "maps";
  std::set<std::string> committed;
  std::map<std::string, std::string> claims;  // id -> the writer holding its .lock
  for (const auto& e : fs::directory_iterator(maps, ec)) {
    const fs::path& p = e.path();
    if (is_map_file(p)) committed.insert(p.stem().string());
    if (p.extension() == ".lock") claims[p.stem().string()] = claim_holder(p);
  }
  for (const auto& e : fs::directory_iterator(maps, ec)) {
    const std::string name = e.path().filename().string();
    const std::string stem = name.substr(0, name.find('.'));
    if (name.find(".tmp-") != std::string::npos) {
      if (leftover(e.path(), writer_in_name(name))) fs::remove_all(e.path(), ec);  // a file or a tile directory
    } else if (e.path().extension() == ".lock" || !committed.count(stem)) {
      const auto claim = claims.find(stem);
      if (leftover(e.path(), claim == claims.end() ? "" : claim->second)) fs::remove(e.path(), ec);
    }
  }
}

void MapStore::refresh() const {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_check_) return;
  next_check_ = now + std::chrono::milliseconds(250);
  std::error_code ec;
  const fs::path dir = data_dir_ / "maps";
  const auto stamp = fs::last_write_time(dir, ec);
  if (ec || stamp == dir_stamp_) return;
  dir_stamp_ = stamp;
  std::set<std::string> on_disk;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (is_map_file(e.path())) on_disk.insert(e.path().stem().string());
  }
  for (auto it = maps_.begin(); it != maps_.end();) {
    if (it->second.info.read_only || on_disk.count(it->first)) {
      ++it;
      continue;
    }
    // Deleted by another replica: plans holding its planning map finish on it.
    cache_.remove_if([&](const CacheEntry& c) { return c.id == it->first; });
    it = maps_.erase(it);
  }
  scan(dir, false, true);
}

void MapStore::scan(const fs::path& dir, bool bundled, bool quiet) const {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (is_map_file(e.path()) && valid_map_id(e.path().stem().string())) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    const std::string id = file.stem().string();
    if (maps_.count(id)) {
      if (!quiet) std::cerr << "drift serve: map " << file << " hides behind the map '" << id << "' found first\n";
      continue;
    }
    try {
      Entry e{describe(id, file, max_cells_), file};
      e.info.read_only = bundled;
      e.info.source = bundled ? "bundled" : "upload";
      e.info.created = iso_of(fs::last_write_time(file));
      if (!bundled && fs::exists(meta_path(file))) {
        const json meta = json::parse(read_file(meta_path(file).string(), 1 << 16));
        e.info.source = meta.value("source", e.info.source);
        e.info.created = meta.value("created", e.info.created);
      }
      maps_.emplace(id, std::move(e));
    } catch (const std::exception& ex) {
      if (!quiet) std::cerr << "drift serve: skipping map " << file << ": " << ex.what() << "\n";
    }
  }
}

const MapStore::Entry& MapStore::entry(const std::string& id) const {
  if (!valid_map_id(id)) throw ApiError(400, "invalid_argument", "map id must be 1-64 letters, digits, '_' or '-'");
  refresh();
  const auto it = maps_.find(id);
  if (it == maps_.end()) throw ApiError(404, "not_found", "no map '" + id + "'");
  return it->second;
}

std::vector<MapInfo> MapStore::list() const {
  std::lock_guard lock(mutex_);
  refresh();
  std::vector<MapInfo> out;
  for (const auto& [id, e] : maps_) out.push_back(e.info);
  return out;
}

MapInfo MapStore::info(const std::string& id) const {
  std::lock_guard lock(mutex_);
  return entry(id).info;
}

OccupancyGrid MapStore::grid(const std::string& id) const {
  fs::path file;
  {
    std::lock_guard lock(mutex_);
    file = entry(id).file;
  }
  try {
    return read_map_file(file.string(), max_cells_);
  } catch (const EngineError& e) {
    // Listed, then spoilt on disk (a tile removed, a file replaced): the server's fault, not the request's.
    throw ApiError(500, "map_unreadable", "map '" + id + "' cannot be read: " + e.what());
  }
}

std::shared_ptr<const PlanningMap> MapStore::planning_map(const std::string& id, const PlanningMapParams& params) {
  auto same = [&](const CacheEntry& e) {
    return e.id == id && e.map->params().footprint == params.footprint && e.map->params().margin == params.margin;
  };
  {
    std::lock_guard lock(mutex_);
    entry(id);
    for (auto it = cache_.begin(); it != cache_.end(); ++it) {
      if (same(*it)) {
        cache_.splice(cache_.begin(), cache_, it);
        return cache_.front().map;
      }
    }
  }
  // Built outside the lock: other maps stay available meanwhile; a rare double build is
  // cheaper than holding every request behind one.
  auto map = std::make_shared<const PlanningMap>(grid(id), params);
  std::lock_guard lock(mutex_);
  if (!maps_.count(id)) throw ApiError(404, "not_found", "map '" + id + "' was deleted");
  cache_.push_front({id, map});
  while (cache_.size() > cache_entries_) cache_.pop_back();
  return map;
}

std::shared_ptr<const PlanningMap> MapStore::default_planning_map(const std::string& id) {
  return planning_map(id, PlanningMapParams{});
}

std::shared_ptr<const CorridorSearch> MapStore::corridor_search(const std::string& id,
                                                               const std::shared_ptr<const PlanningMap>& map) {
  const auto graph = roadway_graph(id);
  return corridors_.get(mutex_, map, [&] {
    // The search refers to the graph, which it holds, and to the planning map, which its
    // caller holds.
    struct Held {
      Held(std::shared_ptr<const RoadwayGraph> g, const PlanningMap& m) : graph(std::move(g)), routing(m, *graph) {}
      std::shared_ptr<const RoadwayGraph> graph;
      CorridorRouting routing;
    };
    auto held = std::make_shared<const Held>(graph, *map);
    return std::shared_ptr<const CorridorSearch>(held, &held->routing.search);
  });
}

void MapStore::require_ready(const std::string& id) const {
  std::lock_guard lock(mutex_);
  refresh();
  std::error_code ec;
  if (valid_map_id(id) && !maps_.count(id) && (reserved_.count(id) || fs::exists(lock_path(id), ec))) {
    throw ApiError(409, "conflict", "map '" + id + "' is still being prepared (an import is writing it): ask again when its job is done");
  }
  entry(id);
}

std::shared_ptr<const RoadwayGraph> MapStore::roadway_graph(const std::string& id) {
  require_ready(id);
  const auto map = default_planning_map(id);
  return graphs_.get(mutex_, map, [&] {
    return std::make_shared<const RoadwayGraph>(extract_roadway_graph(map->grid(), map->clearance()));
  });
}

std::shared_ptr<const MapTiles> MapStore::tiles(const std::string& id) {
  require_ready(id);
  const auto map = default_planning_map(id);
  return tiles_.get(mutex_, map, [&] { return std::make_shared<const MapTiles>(map->grid()); });
}

void MapStore::reserve(const std::string& id) {
  std::lock_guard lock(mutex_);
  if (!valid_map_id(id)) throw ApiError(400, "invalid_argument", "map name must be 1-64 letters, digits, '_' or '-'");
  next_check_ = {};  // another replica may have just written it
  refresh();
  if (maps_.count(id) || reserved_.count(id)) throw ApiError(409, "conflict", "a map named '" + id + "' already exists");
  // The claim other replicas see: whoever creates <id>.lock first writes the map.
  const fs::path claim = lock_path(id);
  for (int attempt = 0;; ++attempt) {
    try {
      if (create_file_exclusively(claim.string(), writer_tag())) break;
    } catch (const EngineError& e) {
      throw ApiError(500, "io_error", e.what());
    }
    // A claim whose writer died, or an old one, is a leftover: take it over once.
    if (attempt == 0 && is_leftover(claim, claim_holder(claim), kLeftoverAge)) {
      std::error_code ec;
      fs::remove(claim, ec);
      continue;
    }
    throw ApiError(409, "conflict", "a map named '" + id + "' is being written by another server");
  }
  std::error_code ec;
  if (fs::exists(data_dir_ / "maps" / (id + ".yaml"), ec) || fs::exists(data_dir_ / "maps" / (id + ".tiles"), ec)) {  // committed by a replica meanwhile
    fs::remove(claim, ec);
    throw ApiError(409, "conflict", "a map named '" + id + "' already exists");
  }
  reserved_.insert(id);
}

void MapStore::release(const std::string& id) {
  std::lock_guard lock(mutex_);
  if (reserved_.erase(id)) {
    std::error_code ec;
    fs::remove(lock_path(id), ec);
  }
}

MapInfo MapStore::commit(const std::string& id, const OccupancyGrid& grid, const std::string& source) {
  if (stores_as_tiles(grid.width(), grid.height())) {
    return commit_tiles(id, source, [&](const std::string& dir) { return write_tile_directory(grid, dir); });
  }
  const fs::path yaml = data_dir_ / "maps" / (id + ".yaml");
  Entry e{describe(id, grid), yaml};
  return publish(id, e, source, [&] {
    write_ros_map(grid, yaml.string(), ".png");  // the YAML last: the commit point
  });
}

MapInfo MapStore::commit_tiles(const std::string& id, const std::string& source,
                               const std::function<TileIndex(const std::string& dir)>& write) {
  const fs::path dir = data_dir_ / "maps" / (id + ".tiles");
  Entry e{{}, dir};
  return publish(id, e, source, [&] {
    const TileIndex t = write(dir.string());  // renamed into place whole: the commit point
    e.info = describe(id, t.width, t.height, t.resolution, {t.origin[0], t.origin[1]}, t.counts);
  });
}

MapInfo MapStore::publish(const std::string& id, Entry& e, const std::string& source, const std::function<void()>& write) {
  const std::string created = iso_utc(std::time(nullptr));
  const fs::path meta = meta_path(e.file);
  write_file_atomically(meta.string(), json{{"source", source}, {"created", created}}.dump());
  try {
    write();
  } catch (...) {
    std::error_code ec;
    fs::remove(meta, ec);
    throw;
  }
  e.info.source = source;  // after write, which may describe the map only once written
  e.info.created = created;
  std::lock_guard lock(mutex_);
  reserved_.erase(id);
  std::error_code ec;
  fs::remove(lock_path(id), ec);
  maps_[id] = e;
  return e.info;
}

void MapStore::remove(const std::string& id) {
  fs::path file;
  {
    std::lock_guard lock(mutex_);
    const Entry& e = entry(id);
    if (e.info.read_only) throw ApiError(403, "read_only", "map '" + id + "' is bundled and cannot be deleted");
    file = e.file;
    maps_.erase(id);
    cache_.remove_if([&](const CacheEntry& c) { return c.id == id; });
  }
  std::error_code ec;
  if (file.extension() == ".tiles") {
    // Out of sight in one step, then removed: never a half-deleted map under its name.
    const fs::path gone = file.string() + ".tmp-" + writer_tag() + "-removed";
    fs::rename(file, gone, ec);
    fs::remove_all(ec ? file : gone, ec);
  } else {
    fs::remove(file, ec);  // first: without its YAML the rest is a leftover, never a map
    fs::remove(fs::path(file).replace_extension(".png"), ec);
  }
  fs::remove(meta_path(file), ec);
}

}  // namespace drift::app
