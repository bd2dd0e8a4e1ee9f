#include "dsgx/spectral/fim.h"

namespace dsgx::spectral {

EdgeEnds edgeEnds(const PoseGraph& graph) {
  EdgeEnds ends;
  ends.reserve(graph.numEdges());
  for (const Edge& e : graph.edges()) ends.emplace_back(e.from, e.to);
  return ends;
}

BlockGraphMatrix fisherInformation(const PoseGraph& graph,
                                   const std::vector<Eigen::MatrixXd>& phi) {
  BlockGraphMatrix y(graph.numNodes(), graph.dof(), edgeEnds(graph), SparseCholesky::Mode::kSimplicial);
  y.setBlocks(phi);
  return y;
}

Criteria sparseFimCriteria(const PoseGraph& graph, const std::vector<Eigen::MatrixXd>& phi,
                           const SpectralConfig& config) {
  BlockGraphMatrix y = fisherInformation(graph, phi);
  return sparseCriteria(y, config);
}

Criteria denseFimCriteria(const PoseGraph& graph, const std::vector<Eigen::MatrixXd>& phi) {
  BlockGraphMatrix y(graph.numNodes(), graph.dof(), edgeEnds(graph), SparseCholesky::Mode::kNone);
  y.setBlocks(phi);
  return denseCriteria(y);
}

}  // namespace dsgx::spectral
