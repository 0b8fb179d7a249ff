// `drift import`: a point cloud (PCD or PLY) to ROS map files, with the import report.
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/cloud/cloud_import.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/grid/map_file.hpp"
#include "server/cli/cli_args.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/run_command.hpp"
#include "server/codec/engine_json.hpp"

namespace drift::cli {

namespace {

using nlohmann::json;

constexpr const char* kImportUsage =
    "usage: drift import CLOUD.pcd|CLOUD.ply -o MAP.yaml|MAP.tiles [--resolution M] [--voxel M]\n"
    "                    [--up auto|x|y|z|-x|-y|-z] [--level N] [--max-slope DEG] [--max-step M]\n"
    "                    [--no-level] [--max-speck M2] [--max-passer M2] [--wall-band MIN,MAX]\n"
    "                    [--keep-unknown] [--max-cells N] [--image pgm|png] [--quiet]\n"
    "  -o            a ROS map (.yaml and its image) or a tile directory (.tiles; docs/map_formats.md)\n"
    "  --up          the cloud's up axis (default: found from its floors and roofs)\n"
    "  --level N     where floors pass over one another, the level to import, 0 the lowest\n"
    "                (default: the one with the most floor)\n"
    "  --max-slope   steeper ground is not free (default 15 deg); --max-step: a step (0.2 m)\n"
    "  --no-level    keep the cloud's frame as it is (by default the largest floor plane, when\n"
    "                it holds a tenth of the scan, is turned level: a tilted scanner)\n"
    "  --max-speck   occupied islands this small alone in free space are dropped (0.3 m^2)\n"
    "  --max-passer  people seen as the scanner went by (floor seen under them, a person's\n"
    "                height and no higher, no wider) up to this size are dropped (8 m^2; 0 keeps them)\n"
    "  --max-cells   the largest grid made (default 67108864; a 2 km x 1 km level at 0.1 m has\n"
    "                200 M cells, and a .tiles output stores only its roadways' tiles)\n";

// Progress on stderr, one line a stage, so a long import shows it is moving.
class StderrProgress : public ImportObserver {
 public:
  explicit StderrProgress(std::ostream& err) : err_(err) {}
  void on_progress(const std::string& stage, double fraction) override {
    err_ << "import: " << stage << " done, " << static_cast<int>(100.0 * fraction + 0.5) << " %\n";
  }

 private:
  std::ostream& err_;
};

}  // namespace

int run_import(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_command("import", kImportUsage, err, [&]() -> int {
    const CliArgs a(args, {"out", "resolution", "voxel", "wall-band", "image", "up", "level", "max-slope", "max-step", "max-speck", "max-passer", "neighbours",
                            "max-cells"},
                    {"keep-unknown", "help", "quiet", "no-level"});
    if (a.has("help")) {
      out << kImportUsage;
      return 0;
    }
    if (a.positional().size() != 1) throw UsageError("give exactly one cloud file");
    const auto out_path = a.get("out");
    if (!out_path) throw UsageError("-o MAP.yaml is required");
    ImportParams params;
    params.resolution = a.number("resolution", params.resolution);
    params.voxel = a.number("voxel", params.voxel);
    if (a.has("wall-band")) {
      const Point2 band = a.pair("wall-band");
      params.wall_min = band.x;
      params.wall_max = band.y;
    }
    params.keep_unknown = a.has("keep-unknown");
    params.up = a.get_or("up", params.up);
    params.level = static_cast<int>(a.integer_in("level", params.level, -1, 1000));
    params.max_slope = a.number("max-slope", params.max_slope);
    params.max_step = a.number("max-step", params.max_step);
    params.level_floor = !a.has("no-level");
    params.max_speck_m2 = a.number("max-speck", params.max_speck_m2);
    params.max_passer_m2 = a.number("max-passer", params.max_passer_m2);
    params.outlier_neighbours = static_cast<int>(a.integer_in("neighbours", params.outlier_neighbours, 0, 26));
    params.max_cells = a.integer_in("max-cells", params.max_cells, 1, 1LL << 31);
    const std::string image = a.get_or("image", "png");
    if (image != "pgm" && image != "png") throw UsageError("--image must be pgm or png");
    StderrProgress progress(err);
    const ImportResult r = import_cloud(a.positional().front(), params, a.has("quiet") ? nullptr : &progress);
    write_map_file(r.grid, *out_path, "." + image);
    json j = codec::to_json(r.report);
    j["map"] = *out_path;
    j["width"] = r.grid.width();
    j["height"] = r.grid.height();
    j["resolution"] = r.grid.resolution();
    j["origin"] = {r.grid.origin().x, r.grid.origin().y};
    out << j.dump() << "\n";
    return 0;
  });
}

}  // namespace drift::cli
