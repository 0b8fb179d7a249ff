#include "engine/grid/roadway_graph.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>
#include <unordered_map>
#include <utility>

#include "engine/core/engine_error.hpp"
#include "engine/core/polyline.hpp"
#include "engine/grid/skeleton_pixels.hpp"

namespace drift {

void RoadwayGraphParams::validate() const {
  auto bad = [](const std::string& m) { throw EngineError(ErrorCode::InvalidArgument, m); };
  if (!(spur_share >= 0 && spur_share <= 4)) bad("roadway graph: spur_share must be 0-4");
  if (!(min_piece_m >= 0 && min_piece_m <= 1000)) bad("roadway graph: min_piece_m must be 0-1000");
  if (!(profile_step_m >= 0.05 && profile_step_m <= 1000)) bad("roadway graph: profile_step_m must be 0.05-1000");
}

const char* to_string(RoadwayNodeKind k) { return k == RoadwayNodeKind::Junction ? "junction" : "dead_end"; }

std::size_t RoadwayGraph::count(RoadwayNodeKind k) const {
  return static_cast<std::size_t>(std::count_if(nodes.begin(), nodes.end(), [k](const RoadwayNode& n) { return n.kind == k; }));
}

namespace {

using Index = SkeletonIndex;

struct RawEdge {
  int from, to;
  std::vector<Index> pixels;  // between the two nodes' pixels
  double length_m;
};

struct Nodes {
  // The node id of each node pixel: a few thousand pixels of a map's hundreds of millions
  // (4 bytes a cell were 0.8 GB at 200 M cells).
  std::unordered_map<Index, int> of;
  std::vector<Index> pixel;   // each node's pixel
  std::vector<RoadwayNodeKind> kind;
  int add(Index i, RoadwayNodeKind k) {
    pixel.push_back(i);
    kind.push_back(k);
    of[i] = static_cast<int>(pixel.size()) - 1;
    return static_cast<int>(pixel.size()) - 1;
  }
  int at(Index i) const {  // -1 for none
    const auto it = of.find(i);
    return it == of.end() ? -1 : it->second;
  }
};

// Ends are dead ends; touching junction pixels are one junction, at its widest pixel.
Nodes find_nodes(const Skeleton& s) {
  Nodes n;
  std::vector<bool> junction(s.size(), false);  // a bit a cell, as the rest below
  for (Index i = 0; i < static_cast<Index>(s.size()); ++i) {
    if (!s.on(i)) continue;
    const int runs = s.crossings(i);
    if (s.branches(i)) junction[static_cast<std::size_t>(i)] = true;
    else if (runs == 1) n.add(i, RoadwayNodeKind::DeadEnd);
  }
  // The corner pixels of a staircase right beside a junction belong to it: else a walk from
  // the junction could take the corner and cut the roadway running past it.
  std::vector<bool> member = junction;
  for (Index i = 0; i < static_cast<Index>(s.size()); ++i) {
    if (!s.on(i) || junction[static_cast<std::size_t>(i)]) continue;
    const auto around = s.around(i);
    const auto count = std::count_if(around.begin(), around.end(), [](Index q) { return q >= 0; });
    const bool beside = std::any_of(around.begin(), around.end(), [&](Index q) { return q >= 0 && junction[static_cast<std::size_t>(q)]; });
    if (count >= 3 && beside) member[static_cast<std::size_t>(i)] = true;
  }
  junction = std::move(member);
  for (Index i = 0; i < static_cast<Index>(s.size()); ++i) {
    if (!junction[static_cast<std::size_t>(i)] || n.at(i) >= 0) continue;
    std::vector<Index> cluster{i}, todo{i};
    const int id = n.add(i, RoadwayNodeKind::Junction);
    while (!todo.empty()) {
      const Index c = todo.back();
      todo.pop_back();
      for (const Index q : s.around(c)) {
        if (q < 0 || !junction[static_cast<std::size_t>(q)] || n.at(q) >= 0) continue;
        n.of[q] = id;
        cluster.push_back(q);
        todo.push_back(q);
      }
    }
    n.pixel[static_cast<std::size_t>(id)] =
        *std::max_element(cluster.begin(), cluster.end(), [&](Index a, Index b) { return s.clearance(a) < s.clearance(b); });
  }
  return n;
}

// Every skeleton path between two nodes (or from a node back to itself) is an edge.
std::vector<RawEdge> trace_edges(const Skeleton& s, Nodes& nodes) {
  std::vector<RawEdge> edges;
  std::vector<bool> visited(s.size(), false);
  std::set<std::pair<int, int>> direct;
  for (int id = 0; id < static_cast<int>(nodes.pixel.size()); ++id) {
    // Every pixel of this node: a junction's cluster is found again around its pixel.
    std::vector<Index> members{nodes.pixel[static_cast<std::size_t>(id)]};
    for (std::size_t m = 0; m < members.size(); ++m) {
      for (const Index q : s.around(members[m])) {
        if (q >= 0 && nodes.at(q) == id && std::find(members.begin(), members.end(), q) == members.end()) {
          members.push_back(q);
        }
      }
    }
    for (const Index m : members) {
      for (const Index q : s.around(m)) {
        if (q < 0) continue;
        const int other = nodes.at(q);
        if (other == id) continue;
        if (other >= 0) {  // two nodes side by side
          if (direct.insert({std::min(id, other), std::max(id, other)}).second) {
            edges.push_back({id, other, {}, s.step_m(m, q)});
          }
          continue;
        }
        if (visited[static_cast<std::size_t>(q)]) continue;
        RawEdge e{id, -1, {q}, s.step_m(m, q)};
        visited[static_cast<std::size_t>(q)] = true;
        for (Index cur = q;;) {
          // A node next to us ends the edge (our own node only once we have left it).
          Index end = -1;
          for (const Index n : s.around(cur)) {
            const int at = n < 0 ? -1 : nodes.at(n);
            if (at >= 0 && (at != id || e.pixels.size() > 2)) end = n;
          }
          if (end >= 0) {
            e.to = nodes.at(end);
            e.length_m += s.step_m(cur, end);
            break;
          }
          const Index next = next_pixel(s, cur, [&](Index n) {
            return visited[static_cast<std::size_t>(n)] || nodes.at(n) >= 0;
          });
          if (next < 0) {
            // A corner pixel of a staircase beside its own node is no roadway; anything
            // else that runs out without a node ends there.
            if (e.pixels.size() <= 2) {
              e.to = -1;
              for (const Index i : e.pixels) visited[static_cast<std::size_t>(i)] = false;  // free for the roadway past it
            } else {
              e.pixels.pop_back();
              e.to = nodes.add(cur, RoadwayNodeKind::DeadEnd);
            }
            break;
          }
          e.length_m += s.step_m(cur, next);
          visited[static_cast<std::size_t>(next)] = true;
          e.pixels.push_back(next);
          cur = next;
        }
        if (e.to >= 0) edges.push_back(std::move(e));
      }
    }
  }
  return edges;
}

int find_root(std::vector<int>& parent, int a) {
  while (parent[static_cast<std::size_t>(a)] != a) a = parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
  return a;
}

// One crossing of wide roadways thins to several junctions (two Y's where roadways cross at
// a slant, a roadway's width apart) joined by edges shorter than kMergeReach times its
// clearance: they become one, at the widest. Junctions left with two edges are no
// junctions (their edges join); with one, a dead end.
constexpr double kMergeReach = 1.5;
void merge_and_join(const Skeleton& s, Nodes& nodes, std::vector<RawEdge>& edges) {
  const int n = static_cast<int>(nodes.pixel.size());
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::uint8_t> internal(edges.size(), 0);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const RawEdge& e = edges[k];
    const auto a = static_cast<std::size_t>(e.from), b = static_cast<std::size_t>(e.to);
    if (e.from == e.to || nodes.kind[a] != RoadwayNodeKind::Junction || nodes.kind[b] != RoadwayNodeKind::Junction) continue;
    if (e.length_m < kMergeReach * std::max(s.clearance(nodes.pixel[a]), s.clearance(nodes.pixel[b]))) {
      internal[k] = 1;
      const int ra = find_root(parent, e.from), rb = find_root(parent, e.to);
      if (ra == rb) continue;
      const bool a_wider = s.clearance(nodes.pixel[static_cast<std::size_t>(ra)]) >= s.clearance(nodes.pixel[static_cast<std::size_t>(rb)]);
      parent[static_cast<std::size_t>(a_wider ? rb : ra)] = a_wider ? ra : rb;
    }
  }
  std::vector<RawEdge> kept;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (internal[k]) continue;
    RawEdge e = std::move(edges[k]);
    const bool was_loop = e.from == e.to;
    e.from = find_root(parent, e.from);
    e.to = find_root(parent, e.to);
    // A short way round between junctions now one is a thinning artefact, not a roadway
    // around a pillar.
    const double reach = kMergeReach * s.clearance(nodes.pixel[static_cast<std::size_t>(e.from)]);
    if (!was_loop && e.from == e.to && e.length_m < 2 * reach) continue;
    kept.push_back(std::move(e));
  }
  edges = std::move(kept);

  // Join through junctions of degree two, until there is none.
  for (bool joined = true; joined;) {
    joined = false;
    std::vector<std::vector<std::size_t>> at(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < edges.size(); ++k) {
      at[static_cast<std::size_t>(edges[k].from)].push_back(k);
      at[static_cast<std::size_t>(edges[k].to)].push_back(k);
    }
    for (int v = 0; v < n && !joined; ++v) {
      const auto& mine = at[static_cast<std::size_t>(v)];
      if (nodes.kind[static_cast<std::size_t>(v)] != RoadwayNodeKind::Junction || mine.size() != 2 || mine[0] == mine[1]) continue;
      RawEdge a = edges[mine[0]], b = edges[mine[1]];
      if (a.to != v) {
        std::reverse(a.pixels.begin(), a.pixels.end());
        std::swap(a.from, a.to);
      }
      if (b.from != v) {
        std::reverse(b.pixels.begin(), b.pixels.end());
        std::swap(b.from, b.to);
      }
      RawEdge c{a.from, b.to, std::move(a.pixels), a.length_m + b.length_m};
      c.pixels.push_back(nodes.pixel[static_cast<std::size_t>(v)]);
      c.pixels.insert(c.pixels.end(), b.pixels.begin(), b.pixels.end());
      const std::size_t hi = std::max(mine[0], mine[1]), lo = std::min(mine[0], mine[1]);
      edges.erase(edges.begin() + static_cast<std::ptrdiff_t>(hi));
      edges.erase(edges.begin() + static_cast<std::ptrdiff_t>(lo));
      edges.push_back(std::move(c));
      nodes.kind[static_cast<std::size_t>(v)] = RoadwayNodeKind::DeadEnd;  // now unused; dropped below
      joined = true;
    }
  }
}

RoadwayEdge finish_edge(const Skeleton& s, const OccupancyGrid& grid, const std::vector<Index>& chain, int from, int to,
                        const RoadwayGraphParams& p) {
  RoadwayEdge e;
  e.from = from;
  e.to = to;
  std::vector<Point2> points;
  points.reserve(chain.size());
  double sum = 0, least = 1e300, walked = 0, next_sample = 0;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    points.push_back(grid.centre_of(s.cell(chain[i])));
    const double c = s.clearance(chain[i]);
    sum += c;
    least = std::min(least, c);
    if (i > 0) walked += s.step_m(chain[i - 1], chain[i]);
    while (walked >= next_sample) {
      e.width_profile_m.push_back(static_cast<float>(2 * c));
      next_sample += p.profile_step_m;
    }
  }
  for (std::size_t i = 1; i + 1 < chain.size(); ++i) e.cells.push_back(s.cell(chain[i]));
  // Within a cell and a half of the pixels: the staircase of the skeleton is not the roadway.
  e.line = simplify_polyline(points, 1.5 * grid.resolution());
  e.length_m = route_length(e.line);
  e.min_clearance_m = least;
  e.min_width_m = 2 * least;
  e.mean_width_m = 2 * sum / static_cast<double>(chain.size());
  return e;
}

}  // namespace

RoadwayGraph extract_roadway_graph(const OccupancyGrid& grid, const DistanceField& clearance, const RoadwayGraphParams& params) {
  params.validate();
  if (clearance.width() != grid.width() || clearance.height() != grid.height()) {
    throw EngineError(ErrorCode::InvalidArgument, "roadway graph: the distance field is not the grid's size");
  }
  Skeleton s(grid, clearance);
  make_minimal(s);
  prune(s, params.spur_share, params.min_piece_m);
  Nodes nodes = find_nodes(s);
  std::vector<RawEdge> raw = trace_edges(s, nodes);
  merge_and_join(s, nodes, raw);

  // Number the nodes that are left (merged ones and joined-through ones are not).
  std::vector<int> used(nodes.pixel.size(), 0);
  for (const RawEdge& e : raw) used[static_cast<std::size_t>(e.from)] = used[static_cast<std::size_t>(e.to)] = 1;
  RoadwayGraph g;
  std::vector<int> id(nodes.pixel.size(), -1);
  std::vector<int> degree(nodes.pixel.size(), 0);
  for (const RawEdge& e : raw) {
    ++degree[static_cast<std::size_t>(e.from)];
    ++degree[static_cast<std::size_t>(e.to)];
  }
  for (std::size_t v = 0; v < nodes.pixel.size(); ++v) {
    if (!used[v]) continue;
    id[v] = static_cast<int>(g.nodes.size());
    RoadwayNode n;
    n.kind = degree[v] == 1 ? RoadwayNodeKind::DeadEnd : RoadwayNodeKind::Junction;
    n.cell = s.cell(nodes.pixel[v]);
    n.at = grid.centre_of(n.cell);
    n.clearance_m = s.clearance(nodes.pixel[v]);
    g.nodes.push_back(n);
  }
  for (const RawEdge& e : raw) {
    std::vector<Index> chain{nodes.pixel[static_cast<std::size_t>(e.from)]};
    chain.insert(chain.end(), e.pixels.begin(), e.pixels.end());
    chain.push_back(nodes.pixel[static_cast<std::size_t>(e.to)]);
    const int a = id[static_cast<std::size_t>(e.from)], b = id[static_cast<std::size_t>(e.to)];
    g.edges.push_back(finish_edge(s, grid, chain, a, b, params));
    g.nodes[static_cast<std::size_t>(a)].edges.push_back(static_cast<int>(g.edges.size()) - 1);
    g.nodes[static_cast<std::size_t>(b)].edges.push_back(static_cast<int>(g.edges.size()) - 1);
  }
  return g;
}

}  // namespace drift
