#include "tests/support/bgl_grid_astar.hpp"

#include <boost/graph/astar_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/global/width_penalty.hpp"
#include "engine/grid/grid_directions.hpp"

namespace drift::test {

namespace {

using Graph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property,
                                                 boost::no_property, boost::no_property, std::uint32_t,
                                                 std::uint32_t>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;

struct FoundGoal {};

class StopAtGoal : public boost::default_astar_visitor {
 public:
  explicit StopAtGoal(Vertex goal) : goal_(goal) {}
  void examine_vertex(Vertex u, const Graph&) const {
    if (u == goal_) throw FoundGoal{};
  }

 private:
  Vertex goal_;
};

class Octile : public boost::astar_heuristic<Graph, double> {
 public:
  Octile(int width, Cell goal, double res) : width_(width), goal_(goal), res_(res) {}
  double operator()(Vertex v) const {
    const double dx = std::abs(static_cast<int>(v % width_) - goal_.x);
    const double dy = std::abs(static_cast<int>(v / width_) - goal_.y);
    return res_ * (dx + dy + (std::sqrt(2.0) - 2.0) * std::min(dx, dy));
  }

 private:
  int width_;
  Cell goal_;
  double res_;
};

}  // namespace

struct BglGridAStar::Impl {
  int width = 0;
  double res = 1.0;
  Graph graph;
  std::vector<double> weights;
  // Per-vertex search state, allocated once; astar_search initialises it on every call.
  std::vector<Vertex> pred;
  std::vector<double> dist, rank;
  std::vector<boost::default_color_type> color;
};

BglGridAStar::BglGridAStar(const OccupancyGrid& grid, bool corner_rule, const TiledField<std::uint16_t>* penalty,
                           double lambda, const TiledField<std::uint8_t>* headings)
    : impl_(std::make_unique<Impl>()) {
  impl_->width = grid.width();
  impl_->res = grid.resolution();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::vector<double> weights;
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      if (!grid.is_free({x, y})) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n{x + dx, y + dy};
          if ((dx == 0 && dy == 0) || !grid.is_free(n)) continue;
          const bool diagonal = dx != 0 && dy != 0;
          if (diagonal && corner_rule && (!grid.is_free({x + dx, y}) || !grid.is_free({x, y + dy}))) continue;
          // With heading masks, the footprint must fit in n facing the step.
          int dir = 0;
          while (kGridDx[dir] != dx || kGridDy[dir] != dy) ++dir;
          if (headings && !((headings->at(n) >> dir) & 1u)) continue;
          const double step = grid.resolution() * (diagonal ? std::sqrt(2.0) : 1.0);
          const auto a = static_cast<std::uint32_t>(grid.index({x, y}));
          const auto b = static_cast<std::uint32_t>(grid.index(n));
          edges.emplace_back(a, b);
          weights.push_back(penalty ? width_step_cost(step, penalty_of(penalty->at({x, y})), penalty_of(penalty->at(n)), lambda) : step);
        }
      }
    }
  }
  // Edges come sorted by source, so the CSR graph keeps them in this order and an edge's
  // index is its position in weights.
  impl_->graph = Graph(boost::edges_are_sorted, edges.begin(), edges.end(),
                       static_cast<std::size_t>(grid.cell_count()));
  impl_->weights = std::move(weights);
  const auto n = static_cast<std::size_t>(grid.cell_count());
  impl_->pred.resize(n);
  impl_->dist.resize(n);
  impl_->rank.resize(n);
  impl_->color.resize(n);
}

BglGridAStar::~BglGridAStar() = default;

double BglGridAStar::search(Cell start, Cell goal) {
  const Graph& g = impl_->graph;
  auto& pred = impl_->pred;
  auto& dist = impl_->dist;
  auto& rank = impl_->rank;
  auto& color = impl_->color;
  const auto s = static_cast<Vertex>(static_cast<std::int64_t>(start.y) * impl_->width + start.x);
  const auto t = static_cast<Vertex>(static_cast<std::int64_t>(goal.y) * impl_->width + goal.x);
  auto index = boost::get(boost::vertex_index, g);
  auto weight = boost::make_iterator_property_map(impl_->weights.begin(), boost::get(boost::edge_index, g));
  try {
    boost::astar_search(g, s, Octile(impl_->width, goal, impl_->res),
                        boost::predecessor_map(boost::make_iterator_property_map(pred.begin(), index))
                            .distance_map(boost::make_iterator_property_map(dist.begin(), index))
                            .rank_map(boost::make_iterator_property_map(rank.begin(), index))
                            .color_map(boost::make_iterator_property_map(color.begin(), index))
                            .weight_map(weight)
                            .visitor(StopAtGoal(t)));
  } catch (const FoundGoal&) {
  }
  return dist[t];
}

}  // namespace drift::test
