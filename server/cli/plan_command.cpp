// `drift plan`: one route on a map file, or every scenario of a Moving AI .scen file.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "engine/core/number_text.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "engine/nav/route_planner.hpp"
#include "engine/grid/map_file.hpp"
#include "engine/grid/movingai_io.hpp"
#include "server/cli/cli_args.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/robot_args.hpp"
#include "server/cli/run_command.hpp"
#include "server/codec/engine_json.hpp"
#include "server/codec/request_json.hpp"
#include "server/foxglove/mcap_sink.hpp"

namespace drift::cli {

namespace {

using nlohmann::json;

constexpr const char* kUsage =
    "usage: drift plan --map FILE --start X,Y[,THETA] --goal X,Y [--cells] [--heuristic NAME]\n"
    "                  [--corner-rule on|off] [--width-term off|h|g] [--lambda L]\n"
    "                  [--footprint rect:LxW|circle:R|poly:x1,y1;x2,y2;...] [--radius R] [--margin M]\n"
    "                  [--max-expansions N] [--max-time-ms T] [--max-cells N]\n"
    "                  [--smooth auto|off|k=K,s=S] [--max-deviation M] [--mcap OUT.mcap]\n"
    "                  [--search auto|hierarchical|flat]\n"
    "       drift plan --scen FILE.scen [--map FILE.map]\n";

SearchParams search_params_from(const CliArgs& a) {
  SearchParams p = improved_search_params();
  if (const auto h = a.get("heuristic")) {
    const auto parsed = heuristic_from_string(*h);
    if (!parsed) throw UsageError("--heuristic must be euclidean, manhattan, chebyshev or octile, got '" + *h + "'");
    p.heuristic = *parsed;
  }
  if (const auto c = a.get("corner-rule")) {
    if (*c != "on" && *c != "off") throw UsageError("--corner-rule must be on or off");
    p.corner_rule = *c == "on";
  }
  if (const auto w = a.get("width-term")) {
    const auto parsed = width_term_from_string(*w);
    if (!parsed) throw UsageError("--width-term must be off, h or g, got '" + *w + "'");
    p.width_term = *parsed;
  }
  p.lambda = a.number("lambda", p.width_term == WidthTerm::Off ? 0.0 : p.lambda);
  p.max_expansions = a.integer("max-expansions", 0);
  p.max_time_ms = a.number("max-time-ms", 0.0);
  p.validate();
  return p;
}

// "auto", "off", or "k=4,s=0.5" (either part may be left out: k = 3, s = 0).
SmoothingParams smoothing_params_from(const CliArgs& a) {
  SmoothingParams p;
  const std::string text = a.get_or("smooth", "auto");
  if (text == "auto") {
    p.mode = SmoothingMode::Auto;
  } else if (text == "off") {
    p.mode = SmoothingMode::Off;
  } else {
    p.mode = SmoothingMode::Manual;
    std::stringstream parts(text);
    std::string part;
    while (std::getline(parts, part, ',')) {
      const auto eq = part.find('=');
      const std::string key = part.substr(0, eq);
      const std::string value = eq == std::string::npos ? "" : part.substr(eq + 1);
      const auto k = key == "k" ? parse_integer(value) : std::nullopt;
      const auto s = key == "s" ? parse_number(value) : std::nullopt;
      if (k && *k >= -1000 && *k <= 1000) {  // validate() names the degrees allowed
        p.manual_degree = static_cast<int>(*k);
      } else if (s) {
        p.manual_s = *s;
      } else {
        throw UsageError("--smooth must be auto, off or k=K,s=S, got '" + text + "'");
      }
    }
  }
  p.max_deviation_m = a.number("max-deviation", 0.0);
  p.validate();
  return p;
}

int run_scenarios(const CliArgs& a, std::ostream& out) {
  const std::string scen_path = *a.get("scen");
  std::string map_path = a.get_or("map", "");
  if (map_path.empty()) {
    map_path = scen_path.size() > 5 && scen_path.ends_with(".scen") ? scen_path.substr(0, scen_path.size() - 5) : scen_path + ".map";
  }
  const auto scenarios = read_movingai_scenarios(scen_path);
  const OccupancyGrid grid = read_map_file(map_path, a.integer("max-cells", kDefaultMaxCells));
  AStar astar(grid);
  SearchParams params;  // classic octile with the corner rule, no width term
  params.heuristic = Heuristic::Octile;
  params.corner_rule = true;
  long long matched = 0;
  double total_us = 0.0, total_closed = 0.0;
  json mismatches = json::array();
  for (const auto& s : scenarios) {
    const auto t0 = std::chrono::steady_clock::now();
    const SearchResult r = astar.search(s.start, s.goal, params);
    total_us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    total_closed += static_cast<double>(r.counters.closed);
    const double tolerance = std::max(1e-4, s.printed_precision + 1e-5);
    const bool ok = r.status == SearchStatus::Found && std::abs(r.length_m - s.optimal_length) <= tolerance;
    if (ok) {
      ++matched;
    } else if (mismatches.size() < 20) {
      mismatches.push_back({{"start", {s.start.x, s.start.y}}, {"goal", {s.goal.x, s.goal.y}},
                            {"expected", s.optimal_length}, {"got", r.length_m}, {"status", to_string(r.status)}});
    }
  }
  out << json{{"map", map_path},
              {"scen", scen_path},
              {"scenarios", scenarios.size()},
              {"matched", matched},
              {"mean_us_per_query", scenarios.empty() ? 0.0 : total_us / static_cast<double>(scenarios.size())},
              {"mean_closed_per_query", scenarios.empty() ? 0.0 : total_closed / static_cast<double>(scenarios.size())},
              {"mismatches", mismatches}}
             .dump()
      << "\n";
  return matched == static_cast<long long>(scenarios.size()) ? 0 : 3;
}

int run_single(const CliArgs& a, std::ostream& out) {
  const auto map_path = a.get("map");
  if (!map_path) throw UsageError("--map FILE is required");
  RouteOptions options;
  options.search = search_params_from(a);
  options.smoothing = smoothing_params_from(a);
  const SearchParams& params = options.search;
  const Pose2 start = a.pose("start");
  const bool heading = a.numbers("start", ',').size() == 3;
  const Point2 goal = a.pair("goal");
  OccupancyGrid grid = read_map_file(*map_path, a.integer("max-cells", kDefaultMaxCells));
  RobotParams robot;
  // Moving AI maps are abstract grids: the robot is a point unless told otherwise.
  if (map_file_kind(*map_path) == MapFileKind::MovingAi) {
    robot.footprint = Footprint::circle(0.0);
    robot.margin = 0.0;
  }
  apply_robot_args(a, robot);
  const PlanningMapParams map_params = PlanningMapParams::for_robot(robot);
  const PlanningMap map(std::move(grid), map_params);
  RoutePlanner planner(map);
  // --search: hierarchical routing on the map's roadway graph (auto: from 4 M cells).
  const std::string search = a.get_or("search", "auto");
  if (search != "auto" && search != "hierarchical" && search != "flat") {
    throw UsageError("--search must be auto, hierarchical or flat, got '" + search + "'");
  }
  const codec::SearchMode mode =
      search == "auto" ? codec::SearchMode::Auto : search == "flat" ? codec::SearchMode::Flat : codec::SearchMode::Hierarchical;
  std::optional<RoadwayGraph> graph;
  std::optional<CorridorRouting> corridor;
  if (codec::hierarchical(mode, map.grid().cell_count())) {
    graph.emplace(extract_roadway_graph(map.grid(), map.clearance()));
    corridor.emplace(map, *graph);
    options.corridor = &corridor->search;
  }
  // --mcap: the search, the smoothing and the routes on the live stream's topics (docs/foxglove.md).
  const auto mcap_path = a.get("mcap");
  std::ostringstream mcap;
  std::optional<foxglove::McapSink> sink;
  std::optional<foxglove::RunPublisher> publisher;
  RouteObservers observers;
  if (mcap_path) {
    sink.emplace(mcap, foxglove::session_prefix("cli"), foxglove::plan_topics());
    publisher.emplace(*sink);
    publisher->map(map);
    observers = {&*publisher, &*publisher};
  }
  Route route;
  if (a.has("cells")) {
    auto to_cell = [](Point2 p, const char* what) {
      if (p.x != std::floor(p.x) || p.y != std::floor(p.y) || std::abs(p.x) > 1e9 || std::abs(p.y) > 1e9) {
        throw UsageError(std::string("--") + what + " with --cells must be integer cell indices");
      }
      return Cell{static_cast<int>(p.x), static_cast<int>(p.y)};
    };
    if (heading) throw UsageError("--start with --cells is X,Y, without a heading");
    route = planner.plan(to_cell({start.x, start.y}, "start"), to_cell(goal, "goal"), options, observers);
  } else if (heading) {
    route = planner.plan(start, goal, options, observers);
  } else {
    route = planner.plan(Point2{start.x, start.y}, goal, options, observers);
  }
  if (publisher) {
    const bool found = route.search.status == SearchStatus::Found;
    publisher->log(found ? foxglove::LogLevel::Info : foxglove::LogLevel::Warning, std::string("plan: ") + to_string(route.search.status));
    if (found) publisher->plan_result(route);
    sink->finish();
    write_file_atomically(*mcap_path, mcap.str());
  }
  out << codec::plan_result_text(route, params, map_params) << "\n";
  return route.search.status == SearchStatus::Found ? 0 : 3;
}

}  // namespace

int run_plan(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_command("plan", kUsage, err, [&]() -> int {
    const CliArgs a(args,
                    {"map", "start", "goal", "heuristic", "corner-rule", "width-term", "lambda", "radius",
                     "footprint", "margin", "max-expansions", "max-time-ms", "max-cells", "scen", "smooth", "max-deviation", "mcap",
                     "search"},
                    {"cells", "help"});
    if (a.has("help")) {
      out << kUsage;
      return 0;
    }
    if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional().front() + "'");
    if (a.has("scen") && a.has("mcap")) throw UsageError("--mcap records one plan; it does not go with --scen");
    return a.has("scen") ? run_scenarios(a, out) : run_single(a, out);
  });
}

}  // namespace drift::cli
