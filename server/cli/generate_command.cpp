// `drift generate`: a synthetic roadway grid map written as ROS map files.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "engine/core/number_text.hpp"
#include "engine/cloud/cloud_file.hpp"
#include "engine/cloud/roadway_cloud.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/grid/mine_level_generator.hpp"
#include "engine/grid/roadway_generator.hpp"
#include "engine/grid/map_file.hpp"
#include "server/cli/cli_args.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/run_command.hpp"

namespace drift::cli {

namespace {

using nlohmann::json;

constexpr const char* kGenerateUsage =
    "usage: drift generate -o|--out MAP.yaml|MAP.tiles [--size WxH] [--resolution R] [--seed N]\n"
    "                      [--image pgm|png] [--mine-level] [--max-cells N]\n"
    "       drift generate --cloud OUT.pcd|OUT.ply [-o TRUTH.yaml] [--size WxH] [--seed N]\n"
    "                      [--density D] [--tilt X,Y] [--grade DEG] [--levels N]\n"
    "                      [--encoding binary_compressed|binary|ascii]\n"
    "                      [--no-clutter]\n"
    "  --size        map extent in metres (default 60x40)\n"
    "  --resolution  [m/cell] (default 0.1)\n"
    "  -o            a ROS map (.yaml and its image) or a tile directory (.tiles: a whole mine\n"
    "                level; docs/map_formats.md)\n"
    "  --max-cells   the largest map written (default 67108864)\n"
    "  --cloud       a lidar-like cloud of the layout; -o then writes the scanned ground truth\n"
    "  --mine-level  a whole mine level (haulage drifts, room-and-pillar panels, sublevel\n"
    "                drifts, a ramp, ventilation connections; --size at least 200x100)\n"
    "                instead of a working face\n";

}  // namespace

int run_generate(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_command("generate", kGenerateUsage, err, [&]() -> int {
    const CliArgs a(args, {"out", "size", "resolution", "seed", "image", "cloud", "density", "tilt", "encoding", "grade", "levels",
                            "max-cells"},
                    {"help", "no-clutter", "mine-level"});
    if (a.has("help")) {
      out << kGenerateUsage;
      return 0;
    }
    if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional().front() + "'");
    const auto out_path = a.get("out");
    const auto cloud_path = a.get("cloud");
    if (!out_path && !cloud_path) throw UsageError("--out MAP.yaml or --cloud OUT.pcd is required");
    RoadwayGeneratorParams params;
    const std::string size = a.get_or("size", "60x40");
    const auto x = size.find('x');
    const auto w = x == std::string::npos ? std::nullopt : parse_number(std::string_view(size).substr(0, x));
    const auto h = x == std::string::npos ? std::nullopt : parse_number(std::string_view(size).substr(x + 1));
    if (!w || !h) throw UsageError("--size must be WxH in metres, e.g. 160x110, got '" + size + "'");
    params.extent_x_m = *w;
    params.extent_y_m = *h;
    const long long seed = a.integer("seed", 1);
    if (seed < 0) throw UsageError("--seed must be >= 0");
    params.seed = static_cast<std::uint64_t>(seed);
    const double resolution = a.number("resolution", 0.1);
    const std::string image = a.get_or("image", "pgm");
    if (image != "pgm" && image != "png") throw UsageError("--image must be pgm or png");

    RoadwayLayout layout;
    if (a.has("mine-level")) {
      MineLevelParams level;
      level.extent_x_m = params.extent_x_m;
      level.extent_y_m = params.extent_y_m;
      level.seed = params.seed;
      layout = generate_mine_level(level);
    } else {
      layout = generate_roadway_layout(params);
    }
    if (cloud_path) {
      RoadwayCloudParams cp;
      cp.seed = params.seed;
      cp.resolution = resolution;
      cp.density = a.number("density", cp.density);
      if (a.has("tilt")) {
        const Point2 t = a.pair("tilt");
        cp.tilt_x = t.x;
        cp.tilt_y = t.y;
      }
      cp.clutter = !a.has("no-clutter");
      cp.grade_deg = a.number("grade", cp.grade_deg);
      cp.levels = static_cast<int>(a.integer_in("levels", cp.levels, 1, 4));
      const std::string enc = a.get_or("encoding", "binary_compressed");
      CloudEncoding encoding = CloudEncoding::PcdBinaryCompressed;
      if (cloud_path->ends_with(".ply")) encoding = CloudEncoding::Ply;
      else if (enc == "binary") encoding = CloudEncoding::PcdBinary;
      else if (enc == "ascii") encoding = CloudEncoding::PcdAscii;
      else if (enc != "binary_compressed") throw UsageError("--encoding must be binary_compressed, binary or ascii");
      const RoadwayCloud cloud = generate_roadway_cloud(layout, cp);
      write_cloud(*cloud_path, cloud.points, encoding);
      // The truth of level k > 0 beside the first: MAP_level1.yaml, ...
      json truths = json::array();
      for (std::size_t k = 0; out_path && k < cloud.level_truths.size(); ++k) {
        std::string path = *out_path;
        if (k > 0) path = path.substr(0, path.rfind(".yaml") == std::string::npos ? path.size() : path.rfind(".yaml")) + "_level" + std::to_string(k) + ".yaml";
        write_map_file(cloud.level_truths[k], path, "." + image);
        truths.push_back(path);
      }
      out << json{{"cloud", *cloud_path}, {"points", cloud.points.size()}, {"seed", params.seed},
                  {"tilt_deg", {cp.tilt_x, cp.tilt_y}}, {"grade_deg", cp.grade_deg}, {"levels", cp.levels},
                  {"truth", out_path ? *out_path : ""}, {"truths", truths}}
                 .dump()
          << "\n";
      return 0;
    }
    const OccupancyGrid grid = rasterize_layout(layout, resolution, a.integer_in("max-cells", kDefaultMaxCells, 1, 1LL << 31));
    write_map_file(grid, *out_path, "." + image);
    out << json{{"map", *out_path},
                {"width", grid.width()},
                {"height", grid.height()},
                {"resolution", grid.resolution()},
                {"roadways", layout.roadways.size()},
                {"free_fraction", static_cast<double>(grid.count(CellState::Free)) / static_cast<double>(grid.cell_count())},
                {"seed", params.seed}}
               .dump()
        << "\n";
    return 0;
  });
}

}  // namespace drift::cli
