#pragma once
// One-to-one matching of two sets under a cost: the maximum number of pairs among the
// admissible ones, and among those the least total cost (an optimal assignment, computed as a
// maximum-weight matching with Boost.Graph).
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace dsgx::eval {

// cost[i][j]: the cost of pairing left i with right j, nullopt when not admissible.
// Costs must be finite and >= 0. Returns (i, j) pairs sorted by i. Deterministic.
using CostMatrix = std::vector<std::vector<std::optional<double>>>;
std::vector<std::pair<std::size_t, std::size_t>> optimalAssignment(const CostMatrix& cost);

}  // namespace dsgx::eval
