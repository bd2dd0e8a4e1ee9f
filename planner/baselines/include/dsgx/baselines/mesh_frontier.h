#pragma once
// Mesh frontiers (the thesis's "cost-utility" baseline, Sec. 7.5): the reconstructed mesh ends
// where space is unobserved, so the vertices on its open border are frontier points.
//
// Deviation, stated: the thesis defines frontier points as "vertices in one triangle". On a
// marching-cubes mesh that set misses almost every border vertex (a border vertex usually
// belongs to two or more triangles of the open fan) and marks none of the interior, so we use
// the standard definition instead: vertices on a boundary edge, an edge used by exactly one
// triangle, on the mesh welded by position (vertices within weld_epsilon_m are one vertex), so
// that seams between separately meshed pieces are not borders.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace dsgx::baselines {

struct IndexedMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Merges vertices within `epsilon_m` of an earlier kept vertex (first come, first kept: a hash
// grid of cell epsilon, 27 cells searched); triangles that collapse (two equal corners) are
// dropped. Deterministic in input order.
IndexedMesh weldVertices(const IndexedMesh& mesh, double epsilon_m);

// Vertices (sorted indices) on an edge used by exactly one triangle.
std::vector<std::uint32_t> boundaryVertices(const IndexedMesh& mesh);

// Euclidean clusters: points joined when within `tolerance_m` (transitively; hash grid of cell
// tolerance). Clusters of fewer than min_points are dropped; each cluster's indices sorted, the
// clusters sorted by their first index.
std::vector<std::vector<std::uint32_t>> euclideanClusters(const std::vector<Eigen::Vector3d>& points,
                                                          double tolerance_m, std::size_t min_points);

}  // namespace dsgx::baselines
