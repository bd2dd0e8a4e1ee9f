#include "dsgx/eval/assignment.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/maximum_weighted_matching.hpp>

namespace dsgx::eval {
namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                    boost::property<boost::edge_weight_t, double>>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;

// Costs become integers (micrometres) so the matching's dual arithmetic is exact; weights are
// doubled because the algorithm halves them.
constexpr double kCostScale = 1e6;

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> optimalAssignment(const CostMatrix& cost) {
  const std::size_t n_left = cost.size();
  std::size_t n_right = 0;
  for (const auto& row : cost) n_right = std::max(n_right, row.size());
  // Cardinality first: every pair weighs `big` minus its cost, with `big` above the sum of
  // all costs, so one pair more always outweighs any saving in cost.
  double total = 0.0;
  for (const auto& row : cost)
    for (const auto& c : row) {
      if (!c) continue;
      if (!std::isfinite(*c) || *c < 0.0)
        throw std::invalid_argument("optimalAssignment: costs must be finite and >= 0");
      total += std::round(*c * kCostScale);
    }
  const double big = total + 1.0;
  Graph g(n_left + n_right);
  bool any = false;
  for (std::size_t i = 0; i < n_left; ++i)
    for (std::size_t j = 0; j < cost[i].size(); ++j) {
      if (!cost[i][j]) continue;
      const double w = 2.0 * (big - std::round(*cost[i][j] * kCostScale));
      boost::add_edge(i, n_left + j, w, g);
      any = true;
    }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (!any) return pairs;
  std::vector<Vertex> mate(n_left + n_right);
  boost::maximum_weighted_matching(g, mate.data());
  const Vertex none = boost::graph_traits<Graph>::null_vertex();
  for (std::size_t i = 0; i < n_left; ++i)
    if (mate[i] != none) pairs.emplace_back(i, static_cast<std::size_t>(mate[i]) - n_left);
  return pairs;
}

}  // namespace dsgx::eval
