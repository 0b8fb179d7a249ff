// The roadway graph: the graph of a generated map has one node per junction and dead end of
// the layout the generator drew it from (the test's own geometry on the layout's centre
// lines). The skeleton under it is held to OpenCV's thinning in tests/peers.
#include "engine/grid/roadway_graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <utility>

#include "engine/core/engine_error.hpp"
#include "engine/grid/mine_level_generator.hpp"
#include "engine/grid/roadway_generator.hpp"
#include "engine/grid/ros_map_io.hpp"
#include "tests/support/sanitizer_build.hpp"

namespace drift {
namespace {

// A layout's junctions (a roadway's end on another, or two centre lines crossing; those
// closer than a half width are one crossing) and dead ends (an end on no other roadway),
// with how far off a graph node may be. Some are in doubt, as the free space itself is:
// an end whose cap only touches another roadway's side, or sticks out past its far wall,
// may thin to a short dead end or to nothing; where two roadways each end on the other (a
// drift leaving near another's end) the junction may be a bend.
struct Expected {
  Point2 at;
  RoadwayNodeKind kind;
  double tolerance;
  bool optional = false;
  bool alcove = false;                   // an optional stub beside a junction
  std::size_t roadway = 0, other = 0;    // a junction at an end: the roadway ending, the one it is on
  double half = 0;                       // a junction's half width
};

// The distance from p to r's centre line, and r's half width there (interpolated along the
// nearest segment, as rasterize_layout draws it).
double half_width_near(const Roadway& r, Point2 p, double* distance) {
  double best = 1e300, half = 0;
  for (std::size_t i = 0; i + 1 < r.vertices.size(); ++i) {
    const Point2 a = r.vertices[i].centre, b = r.vertices[i + 1].centre;
    const double d = point_segment_distance(p, a, b);
    if (d < best) {
      const double len2 = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
      const double t = len2 > 0 ? std::clamp(((p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y)) / len2, 0.0, 1.0) : 0.0;
      best = d;
      half = 0.5 * (r.vertices[i].width_m + t * (r.vertices[i + 1].width_m - r.vertices[i].width_m));
    }
  }
  *distance = best;
  return half;
}

bool crossing(Point2 a, Point2 b, Point2 c, Point2 d, Point2* at) {
  const double den = (b.x - a.x) * (d.y - c.y) - (b.y - a.y) * (d.x - c.x);
  if (std::abs(den) < 1e-12) return false;
  const double t = ((c.x - a.x) * (d.y - c.y) - (c.y - a.y) * (d.x - c.x)) / den;
  const double u = ((c.x - a.x) * (b.y - a.y) - (c.y - a.y) * (b.x - a.x)) / den;
  if (t < 0 || t > 1 || u < 0 || u > 1) return false;
  *at = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
  return true;
}

std::pair<std::vector<Expected>, std::vector<Expected>> expected_nodes(const RoadwayLayout& layout) {
  std::vector<Expected> ends, junctions;
  const auto& rs = layout.roadways;
  for (std::size_t r = 0; r < rs.size(); ++r) {
    for (const RoadwayVertex& end : {rs[r].vertices.front(), rs[r].vertices.back()}) {
      double inside = -1;
      std::size_t on = 0;
      bool touches = false, protrudes = false;
      for (std::size_t s = 0; s < rs.size(); ++s) {
        if (s == r) continue;
        double d = 0;
        const double half = half_width_near(rs[s], end.centre, &d);
        if (d <= half && half > inside) {
          inside = half;
          on = s;
          protrudes = d + 0.5 * end.width_m > half + 0.5;
        } else if (d > half && d < half + 0.5 * end.width_m) {
          touches = true;
        }
      }
      const double cap = 0.5 * end.width_m + 1.0;
      if (inside >= 0) {
        // Where it meets at a slant it runs inside the other for a while: the junction is
        // somewhere between its end and where its centre line leaves the other's walls.
        const std::vector<RoadwayVertex>& v = rs[r].vertices;
        const bool from_front = end.centre == v.front().centre;
        Point2 leaves = end.centre;
        for (std::size_t k = 0; k + 1 < v.size(); ++k) {
          const Point2 a = v[from_front ? k : v.size() - 1 - k].centre, b = v[from_front ? k + 1 : v.size() - 2 - k].centre;
          const double len = distance(a, b);
          bool out = false;
          for (double t = 0; t <= len && !out; t += 0.1) {
            leaves = {a.x + (b.x - a.x) * t / len, a.y + (b.y - a.y) * t / len};
            double d = 0;
            const double half = half_width_near(rs[on], leaves, &d);
            out = d > half;
          }
          if (out) break;
        }
        const Point2 mid{0.5 * (end.centre.x + leaves.x), 0.5 * (end.centre.y + leaves.y)};
        const double half = std::max(inside, 0.5 * end.width_m);
        junctions.push_back({mid, RoadwayNodeKind::Junction, half + 1.0 + 0.5 * distance(end.centre, leaves), false, false, r, on, half});
        if (protrudes) ends.push_back({end.centre, RoadwayNodeKind::DeadEnd, cap, true, true});
      } else {
        ends.push_back({end.centre, RoadwayNodeKind::DeadEnd, cap, touches});
      }
    }
  }
  const std::size_t at_ends = junctions.size();
  for (std::size_t r = 0; r < rs.size(); ++r) {
    for (std::size_t s = r + 1; s < rs.size(); ++s) {
      for (std::size_t i = 0; i + 1 < rs[r].vertices.size(); ++i) {
        for (std::size_t j = 0; j + 1 < rs[s].vertices.size(); ++j) {
          Point2 at;
          if (!crossing(rs[r].vertices[i].centre, rs[r].vertices[i + 1].centre, rs[s].vertices[j].centre,
                        rs[s].vertices[j + 1].centre, &at)) {
            continue;
          }
          bool known = false;  // the T at an end of either
          for (std::size_t k = 0; k < at_ends; ++k) known |= distance(junctions[k].at, at) < junctions[k].tolerance;
          const double half = 0.5 * std::max({rs[r].vertices[i].width_m, rs[r].vertices[i + 1].width_m,
                                              rs[s].vertices[j].width_m, rs[s].vertices[j + 1].width_m});
          if (!known) junctions.push_back({at, RoadwayNodeKind::Junction, half + 1.0, false, false, r, r, half});
        }
      }
    }
  }
  // Two roadways each ending on the other, near each other: one junction, or a bend.
  for (std::size_t a = 0; a < at_ends; ++a) {
    for (std::size_t b = a + 1; b < at_ends; ++b) {
      Expected &p = junctions[a], &q = junctions[b];
      if (p.roadway == q.other && q.roadway == p.other && distance(p.at, q.at) < p.tolerance + q.tolerance) {
        p.optional = q.optional = true;
      }
    }
  }
  // A drift running on from another's end past a stub that may thin away: there the
  // junction may be a bend.
  for (Expected& j : junctions) {
    for (const Expected& e : ends) {
      if (e.optional && !e.alcove && distance(e.at, j.at) < e.tolerance + j.tolerance) j.optional = true;
    }
  }
  return {junctions, ends};
}

// Junctions within 3.5 half widths of each other, or whose reaches overlap, are one place that the graph may show as
// one junction or as several (a slanted crossing thins to two Y's about a width apart); a
// place whose junctions all may be bends may show none.
struct Place {
  std::vector<Expected> members;
  std::size_t least = 0, most = 0, shown = 0;
};

std::vector<Place> places_of(const std::vector<Expected>& junctions) {
  std::vector<int> group(junctions.size());
  for (std::size_t k = 0; k < group.size(); ++k) group[k] = static_cast<int>(k);
  auto root = [&](int k) {
    while (group[static_cast<std::size_t>(k)] != k) k = group[static_cast<std::size_t>(k)];
    return k;
  };
  for (std::size_t a = 0; a < junctions.size(); ++a) {
    for (std::size_t b = a + 1; b < junctions.size(); ++b) {
      const Expected &p = junctions[a], &q = junctions[b];
      const double d = distance(p.at, q.at);
      const bool bend = p.optional && q.optional && d < p.tolerance + q.tolerance;
      if (d < 3.5 * std::max(p.half, q.half) || d < p.tolerance + q.tolerance || bend) group[static_cast<std::size_t>(root(static_cast<int>(b)))] = root(static_cast<int>(a));
    }
  }
  std::vector<Place> places;
  std::vector<int> place_of(junctions.size(), -1);
  for (std::size_t k = 0; k < junctions.size(); ++k) {
    int& p = place_of[static_cast<std::size_t>(root(static_cast<int>(k)))];
    if (p < 0) {
      p = static_cast<int>(places.size());
      places.emplace_back();
    }
    Place& place = places[static_cast<std::size_t>(p)];
    place.members.push_back(junctions[k]);
    place.most = place.members.size();
    place.least = std::max<std::size_t>(place.least, junctions[k].optional ? 0 : 1);
  }
  return places;
}

// Every graph junction lies at a place of the layout's junctions, each place shows as many
// as it may; every required dead end is matched to its own graph dead end, and every graph
// dead end to a required or an optional one.
struct Doubt {
  std::size_t places = 0, exact = 0, ends = 0, sure_ends = 0;
  void add(const Doubt& o) {
    places += o.places;
    exact += o.exact;
    ends += o.ends;
    sure_ends += o.sure_ends;
  }
  // Most of a layout is beyond doubt, or the test proves little.
  void expect_mostly_certain() const {
    EXPECT_GE(static_cast<double>(exact), 0.6 * static_cast<double>(places));
    EXPECT_GE(static_cast<double>(sure_ends), 0.8 * static_cast<double>(ends));
  }
};

Doubt expect_graph_matches_layout(const RoadwayLayout& layout, const RoadwayGraph& g, const std::string& what) {
  auto [junctions, ends] = expected_nodes(layout);
  std::vector<Place> places = places_of(junctions);
  std::size_t exact = 0;
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    const RoadwayNode& node = g.nodes[n];
    if (node.kind != RoadwayNodeKind::Junction) continue;
    Place* at = nullptr;
    double best = 1.0;  // distance over tolerance
    for (Place& p : places) {
      for (const Expected& e : p.members) {
        const double r = distance(node.at, e.at) / e.tolerance;
        if (r <= best) {
          best = r;
          at = &p;
        }
      }
    }
    if (at) ++at->shown;
    else ADD_FAILURE() << what << ": graph junction at (" << node.at.x << ", " << node.at.y << ") is no junction of the layout";
  }
  for (const Place& p : places) {
    exact += p.least == 1 && p.most == 1;
    if (p.shown < p.least || p.shown > p.most) {
      ADD_FAILURE() << what << ": the junction at (" << p.members[0].at.x << ", " << p.members[0].at.y << ") shows as "
                    << p.shown << " graph junctions, not " << p.least << "-" << p.most;
    }
  }
  std::vector<int> taken(g.nodes.size(), 0);
  for (const bool optional : {false, true}) {
    for (const Expected& e : ends) {
      if (e.optional != optional) continue;
      int best = -1;
      double best_d = e.tolerance;
      for (std::size_t n = 0; n < g.nodes.size(); ++n) {
        const double d = distance(g.nodes[n].at, e.at);
        if (!taken[n] && g.nodes[n].kind == RoadwayNodeKind::DeadEnd && d <= best_d) {
          best = static_cast<int>(n);
          best_d = d;
        }
      }
      if (best >= 0) taken[static_cast<std::size_t>(best)] = 1;
      else if (!optional) ADD_FAILURE() << what << ": no graph dead end near (" << e.at.x << ", " << e.at.y << ")";
    }
  }
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    if (g.nodes[n].kind == RoadwayNodeKind::DeadEnd && !taken[n]) {
      ADD_FAILURE() << what << ": graph dead end at (" << g.nodes[n].at.x << ", " << g.nodes[n].at.y << ") is no dead end of the layout";
    }
  }
  const auto sure_ends = std::count_if(ends.begin(), ends.end(), [](const Expected& e) { return !e.optional; });
  const auto stubs = std::count_if(ends.begin(), ends.end(), [](const Expected& e) { return e.alcove; });
  std::cout << what << ": " << places.size() << " junction places (" << exact << " exactly one junction), "
            << ends.size() - stubs << " dead ends (" << sure_ends << " certain) and " << stubs << " possible stubs; the graph: " << g.count(RoadwayNodeKind::Junction) << " junctions, "
            << g.count(RoadwayNodeKind::DeadEnd) << " dead ends, " << g.edges.size() << " edges\n";
  return {places.size(), exact, ends.size() - static_cast<std::size_t>(stubs), static_cast<std::size_t>(sure_ends)};
}

RoadwayLayout layout(std::uint64_t seed, double w, double h) {
  RoadwayGeneratorParams p;
  p.extent_x_m = w;
  p.extent_y_m = h;
  p.seed = seed;
  return generate_roadway_layout(p);
}

TEST(RoadwayGraph, BundledMapsHaveOneNodePerJunctionAndDeadEndOfTheirLayouts) {
  // maps/README.md: how each was generated.
  struct Bundled {
    const char* id;
    std::uint64_t seed;
    double w, h;
  };
  Doubt doubt;
  for (const Bundled& b : {Bundled{"demo", 1, 80, 50}, Bundled{"mine_a", 11, 160, 110}, Bundled{"mine_b", 12, 200, 120}}) {
    const OccupancyGrid g = read_ros_map(std::string(DRIFT_MAPS_DIR) + "/" + b.id + ".yaml");
    const RoadwayGraph graph = extract_roadway_graph(g, DistanceField(g));
    doubt.add(expect_graph_matches_layout(layout(b.seed, b.w, b.h), graph, b.id));
    EXPECT_GT(graph.count(RoadwayNodeKind::Junction), 3u) << b.id;
  }
  doubt.expect_mostly_certain();
}

TEST(RoadwayGraph, GeneratedMapsOfOtherSeeds) {
  Doubt doubt;
  for (std::uint64_t seed = 20; seed < 20 + static_cast<std::uint64_t>(test::samples(12)); ++seed) {  // 12 seeds in release
    const RoadwayLayout l = layout(seed, 120, 80);
    const OccupancyGrid g = rasterize_layout(l, 0.1);
    doubt.add(expect_graph_matches_layout(l, extract_roadway_graph(g, DistanceField(g)), "seed " + std::to_string(seed)));
  }
  doubt.expect_mostly_certain();
}

TEST(RoadwayGraph, GeneratedMineLevels) {
  Doubt doubt;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(test::samples(3)); ++seed) {  // 3 in release
    MineLevelParams p;
    p.extent_x_m = 500;
    p.extent_y_m = 220;
    p.seed = seed;
    const RoadwayLayout l = generate_mine_level(p);
    const OccupancyGrid g = rasterize_layout(l, 0.1);
    const RoadwayGraph graph = extract_roadway_graph(g, DistanceField(g));
    doubt.add(expect_graph_matches_layout(l, graph, "level " + std::to_string(seed)));
    EXPECT_GT(graph.count(RoadwayNodeKind::Junction), 30u);
  }
  doubt.expect_mostly_certain();
}

TEST(RoadwayGraph, EdgesCarryLengthWidthAndClearance) {
  // A straight roadway 30 m long and 4 m wide, with a drift off its middle.
  RoadwayLayout l;
  l.extent_x_m = 40;
  l.extent_y_m = 30;
  l.roadways.push_back({{{{5, 10}, 4.0}, {{35, 10}, 4.0}}});
  l.roadways.push_back({{{{20, 10}, 3.0}, {{20, 24}, 3.0}}});
  const OccupancyGrid g = rasterize_layout(l, 0.1);
  const RoadwayGraph graph = extract_roadway_graph(g, DistanceField(g));
  ASSERT_EQ(graph.count(RoadwayNodeKind::Junction), 1u);
  ASSERT_EQ(graph.count(RoadwayNodeKind::DeadEnd), 3u);
  ASSERT_EQ(graph.edges.size(), 3u);
  for (const RoadwayEdge& e : graph.edges) {
    const RoadwayNode& a = graph.nodes[static_cast<std::size_t>(e.from)];
    const RoadwayNode& b = graph.nodes[static_cast<std::size_t>(e.to)];
    EXPECT_EQ(a.kind == RoadwayNodeKind::Junction, b.kind != RoadwayNodeKind::Junction);
    const RoadwayNode& end = a.kind == RoadwayNodeKind::DeadEnd ? a : b;
    const bool drift = end.at.y > 15;
    // From the junction (20, 10) to near the end of the centre line.
    const double to_end = drift ? 14.0 : 15.0;
    EXPECT_NEAR(e.length_m, to_end, drift ? 1.6 : 2.1);
    EXPECT_NEAR(e.mean_width_m, drift ? 3.0 : 4.0, 0.4);
    EXPECT_LE(e.min_width_m, e.mean_width_m);
    EXPECT_NEAR(e.min_clearance_m, 0.5 * e.min_width_m, 1e-6);
    EXPECT_EQ(e.width_profile_m.size(), static_cast<std::size_t>(std::floor(e.length_m)) + 1) << e.length_m;
    EXPECT_EQ(e.line.front().x, a.at.x);
    EXPECT_EQ(e.line.back().y, b.at.y);
  }
}

TEST(RoadwayGraph, ALoopAroundAPillarAndBadInput) {
  // A ring roadway around a pillar with a drift off it: one junction, one dead end, and the
  // ring as an edge from the junction back to itself.
  RoadwayLayout l;
  l.extent_x_m = 45;
  l.extent_y_m = 30;
  l.roadways.push_back({{{{10, 10}, 3.0}, {{30, 10}, 3.0}, {{30, 20}, 3.0}, {{10, 20}, 3.0}, {{10, 10}, 3.0}}});
  l.roadways.push_back({{{{30, 15}, 3.0}, {{40, 15}, 3.0}}});
  const OccupancyGrid g = rasterize_layout(l, 0.1);
  const RoadwayGraph graph = extract_roadway_graph(g, DistanceField(g));
  ASSERT_EQ(graph.count(RoadwayNodeKind::Junction), 1u);
  ASSERT_EQ(graph.count(RoadwayNodeKind::DeadEnd), 1u);
  ASSERT_EQ(graph.edges.size(), 2u);
  const RoadwayEdge& ring = graph.edges[0].from == graph.edges[0].to ? graph.edges[0] : graph.edges[1];
  EXPECT_EQ(ring.from, ring.to);
  EXPECT_NEAR(ring.length_m, 60.0, 3.0);
  const RoadwayNode& junction = graph.nodes[static_cast<std::size_t>(ring.from)];
  EXPECT_NEAR(junction.at.x, 30, 1.5);
  EXPECT_NEAR(junction.at.y, 15, 1.5);
  EXPECT_EQ(junction.edges.size(), 3u);  // the ring twice and the drift

  OccupancyGrid small(10, 10, 0.1);
  EXPECT_THROW(extract_roadway_graph(small, DistanceField(OccupancyGrid(5, 5, 0.1))), EngineError);
  RoadwayGraphParams bad;
  bad.profile_step_m = 0;
  EXPECT_THROW(extract_roadway_graph(small, DistanceField(small), bad), EngineError);
}

}  // namespace
}  // namespace drift
