#include "dsgx/spectral/trajectory_utility.h"

#include <cmath>

namespace dsgx::spectral {

TrajectoryUtility trajectoryUtility(DOptEvaluator& evaluator, const Branch& branch) {
  const DOptUpdate after = evaluator.evaluate(branch);
  TrajectoryUtility u;
  const double log_before = evaluator.logDOpt();
  u.d_before = std::exp(log_before);
  u.d_after = after.d_opt();
  u.log_ratio = after.log_d_opt - log_before;
  u.relative_change = std::expm1(u.log_ratio);
  u.new_nodes = branch.numNodes();
  u.loop_closures = branch.numLoopClosures();
  return u;
}

TrajectoryUtility trajectoryUtility(const AgentGraph& graph, const std::vector<Pose2>& path,
                                    const HallucinationConfig& config,
                                    const NoveltyFunction& novelty,
                                    const LoopProbabilityFunction& probability) {
  DOptEvaluator evaluator = DOptEvaluator::fromAgentGraph(graph);
  const MarginalInformationFunction marginal = [&evaluator](std::size_t i) {
    return evaluator.marginalInformation(i);
  };
  return trajectoryUtility(evaluator,
                           hallucinate(graph, path, config, novelty, probability, marginal));
}

}  // namespace dsgx::spectral
