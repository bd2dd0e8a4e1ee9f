#include "dsgx/objects/row_split.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <Eigen/Core>

#include "dsgx/mesh/ground_truth_builder.h"
#include "dsgx/objects/euclidean_clustering.h"

namespace dsgx::objects {

using places::GlobalIndex;
using Voxels = std::vector<GlobalIndex>;

namespace {

// The long horizontal axis of the cluster's footprint (the upright box's), unit, z = 0, its
// larger component positive.
Eigen::Vector3d longAxis(const Voxels& cluster, const places::GridGeometry& grid) {
  std::vector<Eigen::Vector3f> centres;
  centres.reserve(cluster.size());
  for (const GlobalIndex& v : cluster) centres.push_back(grid.centerOf(v).cast<float>());
  const mesh::OrientedBox box = mesh::uprightBoundingBox(centres);
  // Of the box's two horizontal axes, the one with the larger extent.
  int best = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(box.rotation.col(a).z()) > 0.5) continue;
    if (best < 0 || box.half_extents_m[a] > box.half_extents_m[best]) best = a;
  }
  Eigen::Vector3d u = best < 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d(box.rotation.col(best));
  u.z() = 0.0;
  if (u.norm() == 0) return Eigen::Vector3d::UnitX();
  // A canonical sign (the larger component positive): the pieces do not depend on it.
  const int major = std::abs(u.x()) >= std::abs(u.y()) ? 0 : 1;
  return (u[major] < 0 ? -u : u).normalized();
}

// The column of the profile in [lo, hi] with the fewest voxels; ties: nearest `nominal`,
// then the lower column.
long thinnestColumn(const std::vector<std::size_t>& profile, long lo, long hi, long nominal) {
  long best = nominal;
  for (long j = lo; j <= hi; ++j) {
    const auto key = [&](long c) { return std::make_pair(profile[c], std::labs(c - nominal)); };
    if (key(j) < key(best)) best = j;
  }
  return best;
}

// Appends the connected parts of `slice` with at least min_points voxels (the others joined to
// the largest), or the slice whole when it has at most one such part.
void appendParts(Voxels& slice, const places::GridGeometry& grid, const RowSplit& split,
                 std::vector<Voxels>& out) {
  if (slice.empty()) return;
  auto parts = euclideanClusters(slice, split.cluster_tolerance_m, grid.voxel_size_m);
  std::stable_sort(parts.begin(), parts.end(),
                   [](const Voxels& a, const Voxels& b) { return a.size() > b.size(); });
  std::size_t big = 0;
  while (big < parts.size() && parts[big].size() >= split.min_points) ++big;
  if (big <= 1) {
    out.push_back(std::move(slice));
    return;
  }
  for (std::size_t p = big; p < parts.size(); ++p)
    parts[0].insert(parts[0].end(), parts[p].begin(), parts[p].end());
  std::sort(parts[0].begin(), parts[0].end());
  for (std::size_t p = 0; p < big; ++p) out.push_back(std::move(parts[p]));
}

}  // namespace

std::vector<Voxels> splitRow(const Voxels& cluster, const places::GridGeometry& grid,
                             const RowSplit& split) {
  if (split.width_m <= 0.0 || cluster.size() < 2) return {cluster};
  const double v = grid.voxel_size_m;
  // Early out (no box search): no horizontal extent exceeds the footprint's diagonal.
  Eigen::Vector2d foot_lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d foot_hi = -foot_lo;
  for (const GlobalIndex& g : cluster) {
    const Eigen::Vector2d c = grid.centerOf(g).head<2>();
    foot_lo = foot_lo.cwiseMin(c);
    foot_hi = foot_hi.cwiseMax(c);
  }
  if ((foot_hi - foot_lo).norm() + 2 * v < split.min_instances * split.width_m) return {cluster};
  const Eigen::Vector3d u = longAxis(cluster, grid);
  std::vector<double> t(cluster.size());
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    t[i] = u.dot(grid.centerOf(cluster[i]));
    t_min = std::min(t_min, t[i]);
    t_max = std::max(t_max, t[i]);
  }
  const double length_m = t_max - t_min + v * u.lpNorm<1>();  // extent of the cubes along u
  if (length_m < split.min_instances * split.width_m) return {cluster};
  const long n = std::max(2L, std::lround(length_m / split.width_m));

  // Occupancy profile along u, one column per voxel width.
  std::vector<long> column(cluster.size());
  long columns = 0;
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    column[i] = std::lround((t[i] - t_min) / v);
    columns = std::max(columns, column[i] + 1);
  }
  std::vector<std::size_t> profile(static_cast<std::size_t>(columns), 0);
  for (const long c : column) ++profile[static_cast<std::size_t>(c)];

  // Cuts: the last column of each piece but the last, increasing.
  const long window = std::max(0L, std::lround(split.width_m / 4 / v));
  std::vector<long> cuts;
  long previous = -1;
  for (long k = 1; k < n; ++k) {
    const long nominal = std::lround(static_cast<double>(k * columns) / n) - 1;
    const long lo = std::max(previous + 1, nominal - window);
    const long hi = std::min(columns - 2, nominal + window);
    if (lo > hi) continue;
    previous = thinnestColumn(profile, lo, hi, std::clamp(nominal, lo, hi));
    cuts.push_back(previous);
  }
  std::vector<Voxels> slices(cuts.size() + 1);
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    const auto piece = std::lower_bound(cuts.begin(), cuts.end(), column[i]) - cuts.begin();
    slices[static_cast<std::size_t>(piece)].push_back(cluster[i]);
  }
  std::vector<Voxels> pieces;
  for (Voxels& slice : slices) appendParts(slice, grid, split, pieces);
  // Pieces too small to be objects join the previous piece (the first joins the next).
  for (std::size_t p = 0; p < pieces.size() && pieces.size() > 1;) {
    if (pieces[p].size() >= split.min_points) {
      ++p;
      continue;
    }
    Voxels& into = p > 0 ? pieces[p - 1] : pieces[p + 1];
    into.insert(into.end(), pieces[p].begin(), pieces[p].end());
    std::sort(into.begin(), into.end());
    pieces.erase(pieces.begin() + static_cast<long>(p));
  }
  return pieces;
}

}  // namespace dsgx::objects
