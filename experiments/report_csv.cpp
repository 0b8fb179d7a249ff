#include <sstream>

#include "experiments/report_writer.hpp"

namespace drift::experiments {

namespace {

// RFC 4180 quoting for the text fields (map names come from file names).
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string q = "\"";
  for (const char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace


std::vector<std::pair<std::string, std::string>> csv_files(const ExperimentResults& res) {
  std::vector<std::pair<std::string, std::string>> files;
  {
    std::ostringstream o;
    o.precision(17);
    o << "map,source,imported,width,height,resolution_m,free_cells,showcase_start_x,showcase_start_y,"
         "showcase_goal_x,showcase_goal_y,import_ms\n";
    for (const ExperimentMap& m : res.maps) {
      const OccupancyGrid& g = m.map->grid();
      o << field(m.name) << ',' << field(m.source) << ',' << (m.imported ? 1 : 0) << ',' << g.width() << ',' << g.height() << ','
        << g.resolution() << ',' << g.count(CellState::Free) << ',' << m.showcase_start.x << ',' << m.showcase_start.y
        << ',' << m.showcase_goal.x << ',' << m.showcase_goal.y << ',' << m.import_report.total_ms << '\n';
    }
    files.emplace_back("maps.csv", o.str());
  }
  {
    std::ostringstream o;
    o.precision(17);
    o << "map,pair,heuristic,start_x,start_y,goal_x,goal_y,found,time_ms,search_nodes,extended_nodes,length_m,"
         "inflection_points\n";
    for (const HeuristicRow& r : res.heuristics) {
      o << field(r.map) << ',' << r.pair << ',' << r.heuristic << ',' << r.start.x << ',' << r.start.y << ',' << r.goal.x
        << ',' << r.goal.y << ',' << (r.found ? 1 : 0) << ',';
      o << r.time_ms << ',' << r.search_nodes << ',' << r.extended_nodes << ',';
      o << r.length_m << ',' << r.inflection_points << '\n';
    }
    files.emplace_back("heuristics.csv", o.str());
  }
  {
    std::ostringstream o;
    o.precision(17);
    o << "map,pair,variant,found,smoothed,time_ms,length_m,inflection_points,sharp_turns,max_curvature,"
         "min_clearance_m,mean_clearance_m,mean_centre_offset_m,corner_crossings\n";
    for (const AblationRow& r : res.ablation) {
      o << field(r.map) << ',' << r.pair << ',' << r.variant << ',' << (r.found ? 1 : 0) << ',' << (r.smoothed ? 1 : 0)
        << ',' << r.time_ms << ',' << r.length_m << ',' << r.inflection_points << ',' << r.sharp_turns << ','
        << r.max_curvature << ',' << r.min_clearance_m << ',' << r.mean_clearance_m << ','
        << r.mean_centre_offset_m << ',' << r.corner_crossings << '\n';
    }
    files.emplace_back("ablation.csv", o.str());
  }
  {
    std::ostringstream o;
    o.precision(17);
    o << "map,pair,branch,degree,s,initial_s,score,max_deviation_m,d_max_m,fits,collisions_avoided,"
         "raw_max_curvature,smoothed_max_curvature,raw_mean_curvature,smoothed_mean_curvature,raw_sharp_turns,"
         "smoothed_sharp_turns,time_ms\n";
    for (const SmoothingRow& r : res.smoothing) {
      o << field(r.map) << ',' << r.pair << ',' << r.branch << ',' << r.degree << ',' << r.s << ',' << r.initial_s << ','
        << r.score << ',' << r.max_deviation_m << ',' << r.d_max_m << ',' << r.fits << ',' << r.collisions_avoided
        << ',' << r.raw_max_curvature << ',' << r.smoothed_max_curvature << ',' << r.raw_mean_curvature << ','
        << r.smoothed_mean_curvature << ',' << r.raw_sharp_turns << ',' << r.smoothed_sharp_turns << ','
        << r.time_ms << '\n';
    }
    files.emplace_back("smoothing.csv", o.str());
  }
  {
    std::ostringstream o;
    o.precision(17);
    o << "map,scenario,controller,footprint,status,collided_with,route_length_m,time_to_goal_s,mean_deviation_m,"
         "max_deviation_m,w_std,w_variation,min_obstacle_distance_m,distance_m,replans,agents,at_fault,not_at_fault,"
         "waited_s,barn_score,survivability_s\n";
    for (const DwaRow& r : res.dwa) {
      o << field(r.map) << ',' << r.scenario << ',' << r.controller << ',' << r.footprint << ',' << r.status << ','
        << r.collided_with << ',' << r.route_length_m << ',' << r.time_to_goal_s << ',' << r.mean_deviation_m << ','
        << r.max_deviation_m << ',' << r.w_std << ',' << r.w_variation << ',' << r.min_obstacle_distance_m << ','
        << r.distance_m << ',' << r.replans << ',' << r.agents << ',' << r.at_fault << ',' << r.not_at_fault << ','
        << r.waited_s << ',' << r.barn_score << ',' << r.survivability_s << '\n';
    }
    files.emplace_back("dwa.csv", o.str());
  }
  return files;
}

}  // namespace drift::experiments
