#include "experiments/experiment_maps.hpp"

#include <filesystem>
#include <limits>

#include "engine/cloud/cloud_import.hpp"
#include "engine/grid/map_file.hpp"
#include "engine/nav/random_pairs.hpp"

namespace drift::experiments {

namespace {

bool is_cloud(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".pcd" || ext == ".ply" || ext == ".PCD" || ext == ".PLY";
}

}  // namespace

ExperimentMap load_experiment_map(const std::string& path) {
  ExperimentMap m;
  m.name = std::filesystem::path(path).stem().string();
  m.source = path;
  OccupancyGrid grid;
  if (is_cloud(path)) {
    ImportResult imported = import_cloud(path, ImportParams{});
    m.imported = true;
    m.import_report = imported.report;
    grid = std::move(imported.grid);
  } else {
    grid = read_map_file(path);
  }
  PlanningMapParams disc;
  disc.footprint = Footprint::circle(0.6);
  m.disc_map = std::make_unique<PlanningMap>(grid, disc);
  m.map = std::make_unique<PlanningMap>(std::move(grid), PlanningMapParams{});
  choose_showcase(m);
  return m;
}

void choose_showcase(ExperimentMap& m) {
  const OccupancyGrid& g = m.map->traversable();
  const std::vector<Cell> region = largest_free_region(g, &m.map->headings());
  double best_low = std::numeric_limits<double>::infinity(), best_high = best_low;
  for (const Cell c : region) {
    const double low = double(c.x) * c.x + double(c.y) * c.y;
    const double dx = g.width() - 1 - c.x, dy = g.height() - 1 - c.y;
    const double high = dx * dx + dy * dy;
    if (low < best_low) best_low = low, m.showcase_start = c;
    if (high < best_high) best_high = high, m.showcase_goal = c;
  }
}

}  // namespace drift::experiments
