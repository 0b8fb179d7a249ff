#include "experiments/paper_claims.hpp"

#include <functional>

#include "experiments/report_format.hpp"
#include "experiments/route_tables.hpp"

namespace drift::experiments {

namespace {

const HeuristicSummary* heuristic(const ReportSummary& s, const std::string& map, const std::string& h) {
  for (const auto& x : s.heuristics)
    if (x.map == map && x.heuristic == h) return &x;
  return nullptr;
}
const AblationSummary* variant(const ReportSummary& s, const std::string& map, const std::string& v) {
  for (const auto& x : s.ablation)
    if (x.map == map && x.variant == v) return &x;
  return nullptr;
}
const DwaSummary* controller(const ReportSummary& s, const std::string& map, const std::string& c) {
  // The claims are about the controllers; they are judged on the tracked chassis, against
  // the worst case (agents that do not see the robot).
  for (const auto& x : s.dwa)
    if (x.map == map && x.controller == c && x.footprint == "rectangle" && x.agents == "non_reactive") return &x;
  return nullptr;
}

// A claim judged per map: check returns whether it holds there and writes its figures.
ClaimCheck per_map(const ExperimentResults& res, std::string claim,
                   const std::function<bool(const std::string& map, std::string& figures)>& check) {
  ClaimCheck c;
  c.claim = std::move(claim);
  for (const ExperimentMap& m : res.maps) {
    std::string figures;
    const bool holds = check(m.name, figures);
    if (figures.empty()) continue;  // nothing measured on this map
    ++c.maps;
    c.maps_holding += holds;
    if (!c.measured.empty()) c.measured += "; ";
    c.measured += m.name + ": " + figures + (holds ? "" : " (no)");
  }
  return c;
}

// Table 1's conclusion: Manhattan is best on one measure of the four heuristics.
ClaimCheck manhattan_least(const ExperimentResults& res, const ReportSummary& s, const std::string& what,
                           const std::function<double(const HeuristicSummary&)>& get, int digits) {
  return per_map(res, "Table 1: with the Manhattan distance the " + what + " is the least of the four heuristics",
                 [&](const std::string& map, std::string& fig) {
                   const HeuristicSummary* man = heuristic(s, map, "manhattan");
                   if (!man || man->found == 0) return false;
                   bool least = true;
                   std::string best = "manhattan";
                   double best_value = get(*man);
                   for (const char* h : {"euclidean", "chebyshev", "octile"}) {
                     const HeuristicSummary* o = heuristic(s, map, h);
                     if (o && o->found > 0 && get(*o) < best_value) best_value = get(*o), best = h, least = false;
                   }
                   fig = "manhattan " + fixed(get(*man), digits) + (least ? "" : ", least " + best + " " + fixed(best_value, digits));
                   return least;
                 });
}

}  // namespace

std::vector<ClaimCheck> check_paper_claims(const ExperimentResults& res, const ReportSummary& s) {
  std::vector<ClaimCheck> out;
  out.push_back(manhattan_least(res, s, "search time", [](const HeuristicSummary& h) { return h.time_ms.mean; }, 2));
  out.push_back(manhattan_least(res, s, "number of search nodes",
                                [](const HeuristicSummary& h) { return h.search_nodes.mean; }, 0));
  out.push_back(manhattan_least(res, s, "number of extended nodes",
                                [](const HeuristicSummary& h) { return h.extended_nodes.mean; }, 0));
  out.push_back(manhattan_least(res, s, "number of inflection points",
                                [](const HeuristicSummary& h) { return h.inflection_points.mean; }, 1));

  for (const char* form : {"corner+h", "corner+g"}) {
    const std::string where = std::string(form) == "corner+h" ? "in h, the paper's form" : "in g, Drift's default";
    out.push_back(per_map(res, "The improved A* plans closer to the roadway centre (width term " + where + ")",
                          [&](const std::string& map, std::string& fig) {
                            const AblationSummary* c = variant(s, map, "classic");
                            const AblationSummary* i = variant(s, map, form);
                            if (!c || !i || c->found == 0 || i->found == 0) return false;
                            fig = "mean centre offset " + fixed(c->mean_centre_offset_m.mean, 2) + " -> " +
                                  fixed(i->mean_centre_offset_m.mean, 2) + " m";
                            return i->mean_centre_offset_m.mean < c->mean_centre_offset_m.mean;
                          }));
  }
  out.push_back(per_map(res, "The improved A* never crosses an obstacle corner on a diagonal move",
                        [&](const std::string& map, std::string& fig) {
                          const AblationSummary* c = variant(s, map, "classic");
                          if (!c || c->found == 0) return false;
                          long improved = 0;
                          for (const AblationVariant& v : ablation_variants()) {
                            const AblationSummary* a = variant(s, map, v.id);
                            if (v.corner_rule && a) improved += a->corner_crossings;
                          }
                          fig = "corner crossings classic " + std::to_string(c->corner_crossings) + " (" +
                                std::to_string(c->routes_crossing) + " routes), with the corner rule " +
                                std::to_string(improved);
                          return improved == 0;
                        }));
  out.push_back(per_map(res, "The improved A*'s path has greatly fewer inflection points than the classic's",
                        [&](const std::string& map, std::string& fig) {
                          const AblationSummary* c = variant(s, map, "classic");
                          const AblationSummary* h = variant(s, map, "corner+h");
                          if (!c || !h || c->found == 0 || h->found == 0) return false;
                          fig = "cell-path inflection points " + fixed(c->inflection_points.mean, 1) + " -> " +
                                fixed(h->inflection_points.mean, 1) + " (before smoothing)";
                          return h->inflection_points.mean < c->inflection_points.mean;
                        }));
  // After smoothing, inflection points are counted on the path the robot follows: its
  // stretches turning faster than 10 deg/m (the cell path's direction changes say nothing
  // of a curve).
  for (const char* form : {kPaperVariant, kImprovedVariant}) {
    const std::string where = std::string(form) == kPaperVariant ? " (width term in h, the paper's method)"
                                                                  : " (width term in g, Drift's default)";
    auto sharp_turns = [&](double factor, std::string& fig, const std::string& map) {
      const AblationSummary* c = variant(s, map, "classic");
      const AblationSummary* p = variant(s, map, form);
      if (!c || !p || c->found == 0 || p->found == 0) return false;
      fig = "turns sharper than 10 deg/m per route " + fixed(c->sharp_turns.mean, 1) + " -> " +
            fixed(p->sharp_turns.mean, 1) + " (" + ratio(p->sharp_turns.mean, c->sharp_turns.mean) +
            "), max curvature " + fixed(c->max_curvature.mean, 2) + " -> " + fixed(p->max_curvature.mean, 2) +
            " rad/m";
      return p->sharp_turns.mean < factor * c->sharp_turns.mean;
    };
    out.push_back(per_map(res, "After smoothing the improved path has fewer inflection points than classic A*'s" + where,
                          [&](const std::string& map, std::string& fig) { return sharp_turns(1.0, fig, map); }));
    out.push_back(per_map(res, "After the adaptive smoothing the path is smooth: greatly fewer sharp turns" + where,
                          [&](const std::string& map, std::string& fig) { return sharp_turns(0.5, fig, map); }));
  }
  out.push_back(per_map(res, "The improved DWA (deviation cost) deviates less from the global path",
                        [&](const std::string& map, std::string& fig) {
                          const DwaSummary* c = controller(s, map, "classic");
                          const DwaSummary* i = controller(s, map, "improved");
                          if (!c || !i || c->runs == 0 || i->runs == 0) return false;
                          fig = "mean deviation " + fixed(c->mean_deviation_m.mean, 3) + " -> " +
                                fixed(i->mean_deviation_m.mean, 3) + " m";
                          return i->mean_deviation_m.mean < c->mean_deviation_m.mean;
                        }));
  out.push_back(per_map(res, "The fused planner avoids the new static and moving obstacles",
                        [&](const std::string& map, std::string& fig) {
                          const DwaSummary* i = controller(s, map, "improved");
                          if (!i || i->runs == 0) return false;
                          fig = std::to_string(i->reached) + " of " + std::to_string(i->runs) + " reached, " +
                                std::to_string(i->collided) + " collisions (" + std::to_string(i->at_fault) +
                                " contacts at fault), " + std::to_string(i->collided_static + i->collided_map) +
                                " with the static world";
                          return i->collided == 0 && i->at_fault == 0;
                        }));
  return out;
}

}  // namespace drift::experiments
