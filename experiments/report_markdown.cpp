// report.md: the tables of the summary, the claim checks and the pictures, in the order of
// the paper's section 4.
#include <sstream>

#include "experiments/report_format.hpp"
#include "experiments/report_writer.hpp"
#include "experiments/route_tables.hpp"

namespace drift::experiments {

namespace {

std::string cell(Cell c) {
  std::ostringstream o;
  o << "(" << c.x << ", " << c.y << ")";
  return o.str();
}

void maps_section(std::ostringstream& o, const ExperimentResults& res) {
  o << "## Maps\n\n"
    << "| map | source | cells | resolution | free cells | showcase start -> goal |\n"
    << "|---|---|---|---|---|---|\n";
  for (const ExperimentMap& m : res.maps) {
    const OccupancyGrid& g = m.map->grid();
    o << "| " << m.name << " | `" << m.source << "`" << (m.imported ? " (imported cloud)" : "") << " | "
      << g.width() << " x " << g.height() << " | " << fixed(g.resolution(), 3) << " m | " << g.count(CellState::Free) << " | "
      << cell(m.showcase_start) << " -> " << cell(m.showcase_goal) << " |\n";
  }
  for (const ExperimentMap& m : res.maps) {
    if (!m.imported) continue;
    const ImportReport& r = m.import_report;
    o << "\n**" << m.name << "** was imported from the point cloud with the default import parameters "
      << "(cloud -> levelled floor -> grid, the paper's section 2.1) in " << fixed(r.total_ms, 0) << " ms: ";
    for (std::size_t i = 0; i < r.stages.size(); ++i)
      o << (i ? ", " : "") << r.stages[i].name << " " << r.stages[i].points << " points";
    o << "; floor tilt " << fixed(r.floor_tilt_deg, 2) << " deg, " << fixed(r.levelled_tilt_deg, 3)
      << " deg after levelling; " << r.floor_points << " floor and " << r.wall_points << " wall points; "
      << r.free_cells << " free, " << r.occupied_cells << " occupied, " << r.unknown_cells << " unknown cells.\n";
  }
  o << "\n";
}

void heuristics_section(std::ostringstream& o, const ReportSummary& s) {
  o << "## Table 1: the four heuristics (classic A*, no corner rule)\n\n"
    << "Mean ± standard deviation over the seeded pairs; *showcase* is the single long route across the map "
    << "(the paper's figures). Search nodes are the cells put on the open list, extended nodes the cells "
    << "closed; inflection points are the direction changes of the cell path.\n\n"
    << "| map | heuristic | found | time [ms] | search nodes | extended nodes | length [m] | inflection points "
    << "| showcase: time [ms] / search / extended / length [m] / inflections |\n"
    << "|---|---|---|---|---|---|---|---|---|\n";
  for (const HeuristicSummary& h : s.heuristics) {
    const HeuristicRow& c = h.showcase;
    o << "| " << h.map << " | " << h.heuristic << " | " << h.found << "/" << h.pairs << " | " << mean_sd(h.time_ms, 2)
      << " | " << mean_sd(h.search_nodes, 0) << " | " << mean_sd(h.extended_nodes, 0) << " | "
      << mean_sd(h.length_m, 1) << " | " << mean_sd(h.inflection_points, 1) << " | ";
    if (c.found)
      o << fixed(c.time_ms, 2) << " / " << c.search_nodes << " / " << c.extended_nodes << " / "
        << fixed(c.length_m, 1) << " / " << c.inflection_points;
    else
      o << "not found";
    o << " |\n";
  }
  o << "\nThe paper picks the Manhattan distance from its Table 1. On an 8-connected grid Manhattan "
    << "overestimates the diagonal cost, so its routes are not always the shortest; Drift keeps the octile "
    << "distance (admissible and consistent, proved against the Moving AI benchmarks) for every route it "
    << "gives, and the ablation below uses octile throughout.\n\n";
}

void ablation_section(std::ostringstream& o, const ReportSummary& s) {
  o << "## Classic A* with the improvements added in turn\n\n"
    << "Octile heuristic. Length, clearance and centre offset are of the path the robot would follow (the "
    << "smoothed curve where smoothing ran), sampled every cell; inflection points and corner crossings are "
    << "of the cell path on the inflated grid; sharp turns are stretches turning faster than 10 deg/m.\n\n"
    << "| map | variant | found | length [m] | inflection points | sharp turns | max curvature [rad/m] "
    << "| min clearance [m] | mean clearance [m] | mean centre offset [m] | corner crossings (routes) | time [ms] |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const AblationSummary& a : s.ablation) {
    std::string label = a.variant;
    for (const AblationVariant& v : ablation_variants())
      if (a.variant == v.id) label = std::string(v.id) + " (" + v.label + ")";
    o << "| " << a.map << " | " << label << " | " << a.found << "/" << a.pairs << " | " << mean_sd(a.length_m, 1)
      << " | " << mean_sd(a.inflection_points, 1) << " | " << mean_sd(a.sharp_turns, 1) << " | "
      << mean_sd(a.max_curvature, 2) << " | " << mean_sd(a.min_clearance_m, 2) << " | "
      << mean_sd(a.mean_clearance_m, 2) << " | " << mean_sd(a.mean_centre_offset_m, 2) << " | "
      << a.corner_crossings << " (" << a.routes_crossing << ") | " << mean_sd(a.time_ms, 2) << " |\n";
  }
  o << "\n";
}

void smoothing_section(std::ostringstream& o, const ReportSummary& s) {
  o << "## Adaptive smoothing of Drift's improved route\n\n"
    << "The degree k and smoothing factor s chosen from the path's complexity S (DESIGN.md, section 3), the "
    << "branch the smoother took, the largest deviation from the raw path against its bound d_max, the "
    << "curvature before and after, and the fitted curves the collision check rejected.\n\n"
    << "| map | routes | k = 3 / 4 / 5 | unchanged / accepted / reduced s / repaired / fell back | S | initial s "
    << "| chosen s | deviation [m] | deviation / d_max | max curvature raw -> smoothed [rad/m] "
    << "| sharp turns raw -> smoothed | curves rejected (routes) | time [ms] |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SmoothingSummary& m : s.smoothing) {
    o << "| " << m.map << " | " << m.routes << " | " << m.degree_count[0] << " / " << m.degree_count[1] << " / "
      << m.degree_count[2] << " | " << m.unchanged << " / " << m.accepted << " / " << m.reduced_s << " / "
      << m.repaired << " / " << m.fell_back << " | " << mean_sd(m.score, 2) << " | " << mean_sd(m.initial_s, 2)
      << " | " << mean_sd(m.s, 2) << " | " << mean_sd(m.max_deviation_m, 3) << " | "
      << mean_sd(m.deviation_ratio, 2) << " | " << mean_sd(m.raw_max_curvature, 2) << " -> "
      << mean_sd(m.smoothed_max_curvature, 2) << " | " << mean_sd(m.raw_sharp_turns, 1) << " -> "
      << mean_sd(m.smoothed_sharp_turns, 1) << " | " << m.collisions_avoided << " (" << m.routes_repaired << ") | "
      << mean_sd(m.time_ms, 2) << " |\n";
  }
  o << "\n";
}

void dwa_table(std::ostringstream& o, const ReportSummary& s, const std::string& agents) {
  o << "| map | controller | footprint | reached | collided (map / static / moving) | contacts at fault / not "
    << "| blocked (unmoved) | timeout | not run | time to goal [s] | BARN score | mean deviation [m] "
    << "| max deviation [m] | w std [rad/s] | w variation, sum of abs(dw) [rad/s] | least gap [m] |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const DwaSummary& d : s.dwa) {
    if (d.agents != agents) continue;
    o << "| " << d.map << " | " << d.controller << " | " << d.footprint << " | " << d.reached << "/" << d.runs << " | "
      << d.collided << " (" << d.collided_map << " / " << d.collided_static << " / " << d.collided_moving << ") | "
      << d.at_fault << " / " << d.not_at_fault << " | " << d.blocked << " (" << d.blocked_unmoved << ") | " << d.timeout
      << " | " << d.start_blocked << " | " << mean_sd(d.time_to_goal_s, 1) << " | " << mean_sd(d.barn_score, 3) << " | "
      << mean_sd(d.mean_deviation_m, 3) << " | " << mean_sd(d.max_deviation_m, 2) << " | " << mean_sd(d.w_std, 3)
      << " | " << mean_sd(d.w_variation, 2) << " | " << fixed(d.min_gap_m, 2) << " |\n";
  }
  o << "\n";
}

void dwa_section(std::ostringstream& o, const ReportSummary& s) {
  o << "## DWA: classic against improved, with people and vehicles in the roadway\n\n"
    << "Each scenario is a 40-70 m route with an ore heap half across it, a miner (a 0.35 m circle, "
    << "0.5-1.5 m/s) walking the roadway towards the robot from ahead on its route, and a 4 m x 2 m vehicle "
    << "coming out of the side roadway at a junction on the route, timed to meet the robot. The agents route "
    << "themselves along the roadways (never through rock or the ore) and keep to their right; a miner's "
    << "route never ends within 3 m of the robot's start. *classic* is the DWA of the paper's eq. (17) without "
    << "the deviation term, seeing movers frozen; *improved_frozen* adds the deviation cost but sees movers "
    << "frozen where they are; *improved* predicts them from what its sensor (10 m, line of sight) has seen, "
    << "kept to the roadway, with an uncertainty that grows (Drift's default); *improved_oracle* reads their "
    << "true futures instead. Every controller has the predictive safety layer between it and the tracks. "
    << "A contact is *at fault* when the robot moved in the 0.5 s before it (|v| > 0.05 m/s or "
    << "|w| > 0.1 rad/s); an at-fault contact ends the run *collided*, one that is not does not. The BARN "
    << "score is success x (L / v_max) / clip(T, 2 L / v_max, 8 L / v_max) with L the route length and T the "
    << "time to goal (1 would be twice as fast as the robot can drive; mean over every run). Deviation is "
    << "from the global path; w fluctuation is the standard deviation of the angular velocity and the sum "
    << "of its changes between control cycles. Each runs with the tracked chassis (*rectangle*, 1.0 m x "
    << "0.6 m) and the paper's *disc* (radius 0.6 m), each planned and checked for its own footprint; "
    << "*blocked* counts in brackets the runs that ended blocked without having moved 10 cm, and a footprint "
    << "that does not fit at a scenario's start is not run (*not run*).\n\n"
    << "### Non-reactive agents (the worst case: they do not see the robot)\n\n";
  dwa_table(o, s, "non_reactive");
  o << "### Yielding agents (a miner stops or steps aside when the robot is close ahead, a vehicle brakes "
    << "to keep its headway)\n\n";
  dwa_table(o, s, "yielding");
  o << "### Survivability\n\nHow long a robot standing still at each scenario's start would last before a "
    << "non-reactive agent touched it (capped at the run's 600 s): the scenarios' own difficulty.\n\n"
    << "| map | scenarios | survivability [s] | least [s] | under 600 s |\n|---|---|---|---|---|\n";
  for (const DwaSummary& d : s.dwa) {
    if (d.agents != "non_reactive" || d.controller != "improved" || d.footprint != "rectangle") continue;
    o << "| " << d.map << " | " << d.survivability_s.n << " | " << mean_sd(d.survivability_s, 1) << " | "
      << fixed(d.survivability_s.n ? d.survivability_s.min : 0.0, 1) << " | ";
    o << d.hit_standing << " |\n";
  }
  o << "\n";
}

void claims_section(std::ostringstream& o, const ReportSummary& s) {
  o << "## The paper's claims, checked\n\n"
    << "Each claim is judged map by map on the means above; \"greatly\" and \"smooth\" are judged as fewer "
    << "than half the classic route's sharp turns. Where a claim does not hold on a map, the figures say so "
    << "with \"(no)\".\n\n"
    << "| claim | verdict | measured |\n|---|---|---|\n";
  for (const ClaimCheck& c : s.claims)
    o << "| " << c.claim << " | **" << c.verdict() << "** | " << c.measured << " |\n";
  o << "\n";
}

void pictures_section(std::ostringstream& o, const std::vector<PictureFiles>& pictures) {
  o << "## Pictures\n\n";
  for (const PictureFiles& p : pictures) {
    o << "### " << p.map << "\n\n";
    auto show = [&](const std::string& file, const char* caption) {
      if (!file.empty()) o << "![" << caption << "](pictures/" << file << ")\n\n*" << caption << "*\n\n";
    };
    show(p.heuristics, "the showcase route with each heuristic (classic A*)");
    show(p.ablation, "the showcase route: classic A*, the paper's method and Drift's default");
    show(p.width, "roadway width heat map (0-8 m)");
    show(p.dwa, "the first DWA scenario: global route, obstacles and each controller's trail");
    show(p.velocity, "linear and angular velocity and the nearest-obstacle gap over time, per controller");
  }
}

}  // namespace

std::string markdown_report(const ExperimentResults& res, const ReportSummary& s,
                            const std::vector<PictureFiles>& pictures, const std::string& command_line) {
  std::ostringstream o;
  o << "# Drift experiments: the paper's section 4 rebuilt\n\n"
    << "Generated by `" << command_line << "` in " << fixed(res.elapsed_s, 1) << " s on "
    << res.config.threads << " threads. " << res.config.pairs << " seeded start/goal pairs per map (at least "
    << fixed(res.config.min_pair_distance_m, 0) << " m apart, in the largest free region), "
    << res.config.dwa_scenarios << " DWA scenarios per map, seed " << res.config.seed
    << ". Every row is in `csv/`; the times vary from run to run, everything else is reproduced exactly by the "
    << "same command.\n\n";
  maps_section(o, res);
  heuristics_section(o, s);
  ablation_section(o, s);
  smoothing_section(o, s);
  dwa_section(o, s);
  claims_section(o, s);
  pictures_section(o, pictures);
  return o.str();
}

}  // namespace drift::experiments
