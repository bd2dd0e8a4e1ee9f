#pragma once
// Reuse of the fill-reducing ordering across the steps of a growing graph (a replay, an
// exploring robot's keyframe graph): the symbolic analysis's ordering step (AMD, ≈ half of it)
// is skipped by giving CHOLMOD the previous step's node ordering with the new nodes appended
// last. Appending is exact (any ordering is) but can fill more than a fresh AMD ordering, e.g.
// when a loop closure joins the appended chain to an old node. So the fill ratio
// nnz(L)/nnz(M_r) of every analysis is compared with the ratio of the last fresh one; when it
// exceeds (1 + max_fill_growth) times that, the next step orders afresh.
// Node-level, so the same policy serves the Laplacian (b = 1) and the FIM (b = ℓ).
#include <cstddef>
#include <vector>

#include "dsgx/spectral/block_graph_matrix.h"

namespace dsgx::spectral {

class OrderingReuse {
 public:
  explicit OrderingReuse(double max_fill_growth = 0.1);

  // Before the first factorize() of `m`, whose nodes 0..n−1 extend the recorded graph's:
  // sets the appended ordering, or nothing (CHOLMOD orders) when a fresh one is due.
  void apply(BlockGraphMatrix& m) const;
  // After m's analysis: records its ordering and fill, and decides whether the next is fresh.
  void record(const BlockGraphMatrix& m);

  std::size_t freshOrderings() const { return fresh_orderings_; }

 private:
  double max_fill_growth_;
  std::vector<int> order_;         // reduced-node elimination order of the recorded graph
  double fresh_fill_ratio_ = 0.0;  // nnz(L)/nnz(M_r) of the last fresh ordering
  bool refresh_ = true;
  std::size_t fresh_orderings_ = 0;
};

}  // namespace dsgx::spectral
