#pragma once
// The full Fisher information matrix of a pose graph (thesis eq. 4.20–4.22):
//   Y = Σ_j E_j ⊗ Φ_j,  Φ_j = Ad_{T_wi⁻¹}ᵀ Φ̃_j Ad_{T_wi⁻¹}  (world frame, at the current poses),
// anchored at node 0 for factorisation (see block_graph_matrix.h).
#include <vector>

#include <Eigen/Core>

#include "dsgx/spectral/block_graph_matrix.h"
#include "dsgx/spectral/criteria.h"
#include "dsgx/spectral/pose_graph.h"

namespace dsgx::spectral {

EdgeEnds edgeEnds(const PoseGraph& graph);

// Y of `graph` with the given world-frame edge informations (one per edge), simplicial CHOLMOD
// factor (the mode CHOLMOD itself picks for the Laplacian). Measured faster for Y than the
// supernodal mode here: MIT scratch replay 0.53 vs 1.45 s CPU, garage replay 22.1 s vs 29.5 s
// with CHOLMOD's automatic choice (supernodal on the larger prefixes); the 3×3 / 6×6-block
// supernodes are too small for the BLAS.
BlockGraphMatrix fisherInformation(const PoseGraph& graph, const std::vector<Eigen::MatrixXd>& phi);

// Sparse criteria of Y: T from the trace, D from the sparse log-determinant, A from the exact
// trace of Y⁺ (optional), E by Lanczos on Y⁺ (shift-invert on the factor), Ẽ by Lanczos on Y.
Criteria sparseFimCriteria(const PoseGraph& graph, const std::vector<Eigen::MatrixXd>& phi,
                           const SpectralConfig& config = {});
// The dense classical baseline (all eigenvalues of the dense Y).
Criteria denseFimCriteria(const PoseGraph& graph, const std::vector<Eigen::MatrixXd>& phi);

}  // namespace dsgx::spectral
