// The map routes: list, upload, metadata, delete, and the map as an image, a grid, tiles and
// its roadway graph.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string_view>

#include "engine/core/number_text.hpp"
#include "engine/grid/map_image.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "engine/grid/tile_directory.hpp"
#include "server/app/api_error.hpp"
#include "server/app/map_json.hpp"
#include "server/codec/graph_json.hpp"
#include "server/codec/grid_bytes.hpp"
#include "server/codec/json_text.hpp"
#include "server/http/rest_api.hpp"
#include "server/http/rest_support.hpp"

namespace drift::http {

namespace fs = std::filesystem;
using app::ApiError;
using codec::json_text;
using nlohmann::json;

void RestApi::list_maps(const ApiRequest&, const RouteParams&, const Reply& reply) {
  json maps = json::array();
  for (const app::MapInfo& info : store_.list()) maps.push_back(app::to_json(info));
  reply(json_response(200, json_text({{"maps", maps}})));
}

void RestApi::upload_map(const ApiRequest& req, const RouteParams&, const Reply& reply) {
  // The upload file is ours from here: it becomes the map or it goes, whatever is refused
  // (a start-up clean-up no longer sweeps it: it may be a live replica's).
  struct Cleanup {
    fs::path path;
    ~Cleanup() {
      std::error_code ec;
      if (!path.empty()) fs::remove(path, ec);
    }
  } cleanup{req.upload};
  const HttpTarget& t = req.target;
  const auto name = t.param("name");
  const auto format = t.param("format");
  if (!name) throw ApiError(400, "invalid_argument", "query parameter 'name' (the new map's id) is required");
  if (!format) throw ApiError(400, "invalid_argument", "query parameter 'format' (png, pgm, pcd or ply) is required");
  if (*format != "png" && *format != "pgm" && *format != "pcd" && *format != "ply") {
    throw ApiError(400, "invalid_argument", "format must be png or pgm (a ROS map image) or pcd or ply (a cloud)");
  }
  if (req.upload.empty() || req.upload_bytes == 0) throw ApiError(400, "invalid_argument", "the upload is empty");
  store_.reserve(*name);
  try {
    if (*format == "pcd" || *format == "ply") {
      ImportParams params;
      params.resolution = query_number(t, "resolution", params.resolution, 0.01, 10.0);
      params.voxel = params.resolution;
      if (const auto up = t.param("up")) params.up = *up;
      params.level = static_cast<int>(query_number(t, "level", -1, -1, 1000));
      if (params.level != query_number(t, "level", -1, -1, 1000)) throw ApiError(400, "invalid_argument", "level must be a whole number");
      params.max_slope = query_number(t, "max_slope", params.max_slope, 1.0, 45.0);
      params.max_step = query_number(t, "max_step", params.max_step, 0.0, 2.0);
      params.level_floor = query_number(t, "level_floor", 1.0, 0.0, 1.0) != 0.0;
      params.max_cells = store_.max_cells();
      params.validate();
      // The importer reads by extension.
      const fs::path cloud = fs::path(req.upload).replace_extension("." + *format);
      fs::rename(req.upload, cloud);
      cleanup.path.clear();
      const std::string job = jobs_.start_import(*name, cloud, params);
      ApiResponse r = json_response(202, json_text({{"job", *jobs_.view(job)}}));
      r.headers.emplace_back("Location", "/api/v1/jobs/" + job);
      return reply(std::move(r));
    }
    RosMapInfo info;
    if (const auto yaml = t.param("yaml")) {
      info = parse_ros_map_yaml(*yaml);
    } else {
      info.resolution = query_number(t, "resolution", 0.0, 1e-4, 1e3);
      if (info.resolution == 0.0) {
        throw ApiError(400, "invalid_argument", "a ROS map needs 'yaml' (the YAML text) or 'resolution' in the query");
      }
      info.origin[0] = query_number(t, "origin_x", 0.0, -1e6, 1e6);
      info.origin[1] = query_number(t, "origin_y", 0.0, -1e6, 1e6);
      info.negate = query_number(t, "negate", 0.0, 0.0, 1.0) != 0.0;
    }
    // The image goes through the engine's reader, which checks everything.
    const fs::path image = fs::path(req.upload).replace_extension("." + *format);
    fs::rename(req.upload, image);
    cleanup.path = image;
    std::int64_t w = 0, h = 0;
    const bool huge = sniff_image_file_size(image.string(), w, h) && w > 0 && h > 0 && store_.stores_as_tiles(w, h);
    const app::MapInfo stored =
        huge ? store_.commit_tiles(*name, "upload", [&](const std::string& dir) {
                 return ros_image_to_tile_directory(image.string(), info, dir, store_.max_cells());
               })
             : store_.commit(*name, read_ros_map_image(image.string(), info, store_.max_cells()), "upload");
    ApiResponse r = json_response(201, json_text({{"map", app::to_json(stored)}}));
    r.headers.emplace_back("Location", "/api/v1/maps/" + *name);
    reply(std::move(r));
  } catch (...) {
    store_.release(*name);
    throw;
  }
}

void RestApi::map_info(const ApiRequest&, const RouteParams& params, const Reply& reply) {
  reply(json_response(200, json_text(app::to_json(store_.info(params.at(0))))));
}

void RestApi::delete_map(const ApiRequest&, const RouteParams& params, const Reply& reply) {
  store_.remove(params.at(0));
  reply(json_response(200, json_text({{"deleted", params.at(0)}})));
}

void RestApi::map_image(const ApiRequest&, const RouteParams& params, const Reply& reply) {
  ApiResponse r;
  r.content_type = "image/png";
  r.body = ros_map_image_bytes(store_.default_planning_map(params.at(0))->grid(), ".png");
  reply(std::move(r));
}

void RestApi::map_grid(const ApiRequest& req, const RouteParams& params, const Reply& reply) {
  const std::string& id = params.at(0);
  const std::string format = req.target.param("format").value_or("yaml");
  const auto map = store_.default_planning_map(id);
  ApiResponse r;
  if (format == "yaml") {
    r.content_type = "application/yaml";
    r.body = ros_map_yaml(ros_map_info_of(map->grid(), id + ".png"));
    return reply(std::move(r));
  }
  if (format != "binary" && format != "width")
    throw ApiError(400, "invalid_argument", "format must be yaml, binary or width");
  r.content_type = "application/octet-stream";
  r.body = codec::grid_layer_message(*map, format == "width" ? codec::GridLayer::Width : codec::GridLayer::Cells);
  reply(std::move(r));
}

void RestApi::map_tile(const ApiRequest& req, const RouteParams& params, const Reply& reply) {
  const std::string& id = params.at(0);
  const std::string if_none_match = req.if_none_match;
  // params: id, z, x, "y.png".
  constexpr std::string_view kSuffix = ".png";
  const std::string& last = params.at(3);
  if (!last.ends_with(kSuffix)) throw ApiError(404, "not_found", "tiles are served as /api/v1/maps/{id}/tiles/{z}/{x}/{y}.png");
  int zxy[3] = {0, 0, 0};
  const std::string_view texts[3] = {params.at(1), params.at(2), std::string_view(last).substr(0, last.size() - kSuffix.size())};
  for (int i = 0; i < 3; ++i) {
    const auto v = parse_integer(texts[i]);
    if (!v || *v < 0 || *v > 1'000'000)
      throw ApiError(400, "invalid_argument", "tile z, x and y must be whole numbers from 0, not '" + std::string(texts[i].substr(0, 32)) + "'");
    zxy[i] = static_cast<int>(*v);
  }
  store_.require_ready(id);  // a 404 or 409 now, not from a worker
  // A job: the first tile of a map builds its pyramid.
  pool_.submit_job([this, id, zxy, if_none_match, reply] {
    guarded(reply, [&] {
      const auto tiles = store_.tiles(id);
      const auto [z, x, y] = zxy;
      // The image's content and the tile: a map made again under its id with other cells
      // gets other ETags.
      std::string etag = "\"";
      etag.append(std::to_string(tiles->fingerprint())).append("-").append(std::to_string(z)).append("-")
          .append(std::to_string(x)).append("-").append(std::to_string(y)).append("\"");
      ApiResponse r;
      if (if_none_match == etag && tiles->has_tile(z, x, y)) {
        r.status = 304;
      } else {
        r.body = tiles->tile_png(z, x, y);  // NotFound (404) outside the pyramid
        r.content_type = "image/png";
      }
      r.headers.emplace_back("ETag", etag);
      r.headers.emplace_back("Cache-Control", "no-cache");  // revalidated: a 304 while the map is the same
      reply(std::move(r));
    });
  });
}

void RestApi::map_graph(const ApiRequest&, const RouteParams& params, const Reply& reply) {
  const std::string id = params.at(0);
  store_.require_ready(id);  // a 404 or 409 now, not from a worker
  pool_.submit_job([this, id, reply] {
    guarded(reply, [&] { reply(json_response(200, json_text(codec::to_json(*store_.roadway_graph(id), {})))); });
  });
}

}  // namespace drift::http
