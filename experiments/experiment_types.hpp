#pragma once
// What `drift experiments` runs and what it measures: the configuration, one row per
// measured plan or run (written as CSV), and the traces the pictures are drawn from.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/cloud/import_params.hpp"
#include "engine/core/geometry.hpp"
#include "engine/global/planning_map.hpp"
#include "engine/local/obstacles.hpp"

namespace drift::experiments {

struct ExperimentConfig {
  std::vector<std::string> maps;  // ROS .yaml / Moving AI .map, or a .pcd / .ply cloud to import
  int pairs = 100;                // seeded start/goal pairs per map
  int dwa_scenarios = 50;         // seeded obstacle scenarios per map
  std::uint64_t seed = 1;
  int threads = 2;
  double min_pair_distance_m = 10.0;  // straight-line distance between a pair's cells
  void validate() const;              // throws EngineError(InvalidArgument)
};

struct ExperimentMap {
  std::string name;    // file stem
  std::string source;  // the file it came from
  bool imported = false;
  ImportReport import_report;  // when imported
  std::unique_ptr<PlanningMap> map;       // for the tracked chassis (1.0 m x 0.6 m)
  std::unique_ptr<PlanningMap> disc_map;  // for the paper's disc (radius 0.6 m), for the DWA rows
  Cell showcase_start, showcase_goal;  // the single showcase route (paper's figures)
};

// Table 1: one classic A* search per heuristic and pair (pair -1 is the showcase route).
struct HeuristicRow {
  std::string map;
  int pair = 0;
  std::string heuristic;
  Cell start, goal;
  bool found = false;
  double time_ms = 0.0;
  std::int64_t search_nodes = 0;    // opened
  std::int64_t extended_nodes = 0;  // closed
  double length_m = 0.0;
  int inflection_points = 0;
};

// Classic A* with the improvements added in turn.
struct AblationRow {
  std::string map;
  int pair = 0;
  std::string variant;
  bool found = false;
  bool smoothed = false;
  double time_ms = 0.0;             // search, plus smoothing where it ran
  double length_m = 0.0;            // of the path the robot would follow [m]
  int inflection_points = 0;        // of the cell path
  int sharp_turns = 0;              // of the metric path (PathShape: > 10 deg/m at 0.5 m)
  double max_curvature = 0.0;       // [rad/m], PathShape
  double min_clearance_m = 0.0;     // sampled every cell along the metric path
  double mean_clearance_m = 0.0;
  double mean_centre_offset_m = 0.0;
  int corner_crossings = 0;         // of the cell path, on the inflated grid
};

// The adaptive smoothing of Drift's improved route, one row per pair.
struct SmoothingRow {
  std::string map;
  int pair = 0;
  std::string branch;  // unchanged / accepted / reduced_s / repaired / fell_back
  int degree = 0;
  double s = 0.0, initial_s = 0.0;
  double score = 0.0;  // complexity S
  double max_deviation_m = 0.0, d_max_m = 0.0;
  int fits = 0;
  int collisions_avoided = 0;  // fitted curves the collision check rejected
  double raw_max_curvature = 0.0, smoothed_max_curvature = 0.0;    // [rad/m]
  double raw_mean_curvature = 0.0, smoothed_mean_curvature = 0.0;  // [rad/m]
  int raw_sharp_turns = 0, smoothed_sharp_turns = 0;
  double time_ms = 0.0;
};

// One simulated run with one controller on one seeded obstacle scenario.
struct DwaRow {
  std::string map;
  int scenario = 0;
  std::string controller;  // classic / improved_frozen / improved / improved_oracle
  std::string footprint;   // rectangle (the chassis) / disc (the paper's circle)
  std::string agents;      // non_reactive / yielding
  std::string status;      // reached / collided / blocked / timeout / not_run (the footprint does not fit)
  std::string collided_with;
  double route_length_m = 0.0;
  double time_to_goal_s = 0.0;
  double mean_deviation_m = 0.0, max_deviation_m = 0.0;
  double w_std = 0.0, w_variation = 0.0;
  double min_obstacle_distance_m = 0.0;
  double distance_m = 0.0;  // driven
  int replans = 0;
  int at_fault = 0, not_at_fault = 0;  // contacts with movers, by whose fault
  double waited_s = 0.0;               // standing for movers that blocked the way
  double barn_score = 0.0;             // success x (L / v_max) / clip(T, 2 L / v_max, 8 L / v_max)
  double survivability_s = 0.0;        // the scenario's: a robot standing at the start lasts this long
};

struct NamedPath {
  std::string label;
  std::vector<Point2> points;
};

struct DwaTrace {
  std::string controller;
  std::vector<double> t, v, w, gap;
  std::vector<Point2> trail;
  std::vector<std::vector<Point2>> agent_trails;  // each agent's, in the same run
};

// What the pictures of one map show.
struct MapPictures {
  std::vector<NamedPath> heuristic_routes;  // the showcase route per heuristic
  std::vector<NamedPath> ablation_routes;   // the showcase route per variant
  std::vector<Point2> dwa_route;            // the first DWA scenario's global route
  std::vector<StaticObstacle> dwa_statics;
  std::vector<DwaTrace> dwa_traces;
};

struct ExperimentResults {
  ExperimentConfig config;
  std::vector<ExperimentMap> maps;
  std::vector<MapPictures> pictures;  // one per map
  std::vector<HeuristicRow> heuristics;
  std::vector<AblationRow> ablation;
  std::vector<SmoothingRow> smoothing;
  std::vector<DwaRow> dwa;
  double elapsed_s = 0.0;
};

}  // namespace drift::experiments
