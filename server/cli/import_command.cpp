// `drift import`: a point cloud (PCD or PLY) to ROS map files, with the import report.
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/cloud/cloud_import.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "server/cli/cli_args.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/run_command.hpp"
#include "server/codec/engine_json.hpp"

namespace drift::cli {

namespace {

using nlohmann::json;

constexpr const char* kUsage =
    "usage: drift import CLOUD.pcd|CLOUD.ply -o MAP.yaml [--resolution M] [--voxel M]\n"
    "                    [--wall-band MIN,MAX] [--keep-unknown] [--image pgm|png] [--quiet]\n";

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
  return run_command("import", kUsage, err, [&]() -> int {
    const CliArgs a(args, {"out", "resolution", "voxel", "wall-band", "image"}, {"keep-unknown", "help", "quiet"});
    if (a.has("help")) {
      out << kUsage;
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
    const std::string image = a.get_or("image", "png");
    if (image != "pgm" && image != "png") throw UsageError("--image must be pgm or png");
    StderrProgress progress(err);
    const ImportResult r = import_cloud(a.positional().front(), params, a.has("quiet") ? nullptr : &progress);
    write_ros_map(r.grid, *out_path, "." + image);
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
