#include "dsgx/spectral/ordering_reuse.h"

#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {

OrderingReuse::OrderingReuse(double max_fill_growth) : max_fill_growth_(max_fill_growth) {
  if (!(max_fill_growth >= 0.0)) throw PoseGraphError("max_fill_growth must be >= 0");
}

void OrderingReuse::apply(BlockGraphMatrix& m) const {
  const std::size_t nr = m.numNodes() < 2 ? 0 : m.numNodes() - 1;
  if (refresh_ || order_.empty() || order_.size() > nr) return;
  std::vector<int> order = order_;
  for (std::size_t q = order_.size(); q < nr; ++q) order.push_back(static_cast<int>(q));
  m.setNodeOrdering(std::move(order));
}

void OrderingReuse::record(const BlockGraphMatrix& m) {
  std::vector<int> order = m.nodeOrdering();
  if (order.empty() || m.reducedNonZeros() == 0) {
    refresh_ = true;
    return;
  }
  const double ratio = m.analysisFactorNonZeros() / static_cast<double>(m.reducedNonZeros());
  if (!m.hasGivenOrdering()) {
    fresh_fill_ratio_ = ratio;
    ++fresh_orderings_;
  }
  refresh_ = ratio > (1.0 + max_fill_growth_) * fresh_fill_ratio_;
  order_ = std::move(order);
}

}  // namespace dsgx::spectral
