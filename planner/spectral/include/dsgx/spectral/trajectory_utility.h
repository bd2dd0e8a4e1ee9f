#pragma once
// The trajectory term of the planner's utility: the relative change of the agent pose graph's
// D-opt (the weighted-Laplacian estimate of eq. 4.37, normalisation of criteria.h) that a
// candidate path would cause,
//
//   relative_change = (D_after − D_before) / D_before = expm1(log D_after − log D_before),
//
// computed from log-determinants (no overflow on large graphs; expm1 keeps small changes
// accurate). The relative form is the default because it is dimensionless, comparable across
// graph sizes and the same "% change of D-opt" that the stopping criterion (eq. 5.15) monitors;
// log_ratio = log(D_after / D_before) is reported as well (it is additive over successive
// decisions, and ≈ relative_change for small changes). A path into the unknown adds weakly
// tied nodes, so its D-opt change is negative; a path that closes loops adds more spanning
// trees and scores higher.
#include <cstddef>
#include <vector>

#include "dsgx/spectral/agent_graph.h"
#include "dsgx/spectral/hallucination.h"
#include "dsgx/spectral/low_rank_dopt.h"

namespace dsgx::spectral {

struct TrajectoryUtility {
  double d_before = 0.0;
  double d_after = 0.0;
  double log_ratio = 0.0;        // log D_after − log D_before
  double relative_change = 0.0;  // (D_after − D_before) / D_before
  std::size_t new_nodes = 0;
  std::size_t loop_closures = 0;
};

// From an evaluator built once per decision (DOptEvaluator::fromAgentGraph) and a branch
// hallucinated from the same graph: one low-rank update, no refactorisation.
TrajectoryUtility trajectoryUtility(DOptEvaluator& evaluator, const Branch& branch);

// Convenience for a single path: factorises the graph's Laplacian, hallucinates, evaluates.
TrajectoryUtility trajectoryUtility(const AgentGraph& graph, const std::vector<Pose2>& path,
                                    const HallucinationConfig& config = {},
                                    const NoveltyFunction& novelty = {},
                                    const LoopProbabilityFunction& probability = {});

}  // namespace dsgx::spectral
