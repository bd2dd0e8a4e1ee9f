#include "dsgx/objects/object_attributes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <Eigen/SVD>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/ground_truth_builder.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/objects/wall_completion.h"

namespace dsgx::objects {

Eigen::AlignedBox3d voxelCubesAabb(const std::vector<places::GlobalIndex>& voxels,
                                   const places::GridGeometry& grid) {
  Eigen::AlignedBox3d box;
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(grid.voxel_size_m / 2);
  for (const auto& v : voxels) {
    const Eigen::Vector3d c = grid.centerOf(v);
    box.extend(c - half);
    box.extend(c + half);
  }
  return box;
}

mesh::OrientedBox fitCubesAlong(const std::vector<places::GlobalIndex>& voxels,
                                const places::GridGeometry& grid, const Eigen::Matrix3d& rotation) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& v : voxels) {
    const Eigen::Vector3d local = rotation.transpose() * grid.centerOf(v);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  mesh::OrientedBox out;
  out.rotation = rotation;
  if (voxels.empty()) return out;
  Eigen::Vector3d widen;
  for (int a = 0; a < 3; ++a) widen[a] = grid.voxel_size_m / 2 * rotation.col(a).lpNorm<1>();
  out.center = rotation * ((lo + hi) / 2);
  out.half_extents_m = (hi - lo) / 2 + widen;
  return out;
}

namespace {
// The nearest proper rotation to `r` (axes from float corners are not quite orthonormal).
Eigen::Matrix3d properRotation(const Eigen::Matrix3d& r) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d out = svd.matrixU() * svd.matrixV().transpose();
  if (out.determinant() < 0) out.col(2) = -out.col(2);
  return out;
}
double volume(const mesh::OrientedBox& b) { return 8.0 * b.half_extents_m.prod(); }
}  // namespace

namespace {
std::vector<Eigen::Vector3f> centresOf(const std::vector<places::GlobalIndex>& voxels,
                                       const places::GridGeometry& grid) {
  std::vector<Eigen::Vector3f> centres;
  centres.reserve(voxels.size());
  for (const auto& v : voxels) centres.push_back(grid.centerOf(v).cast<float>());
  return centres;
}
// Of the grid's axes and `candidates`, the ones whose cube-enclosing box is smallest.
mesh::OrientedBox smallestBox(const std::vector<places::GlobalIndex>& voxels,
                              const places::GridGeometry& grid,
                              std::initializer_list<Eigen::Matrix3d> candidates) {
  mesh::OrientedBox best = fitCubesAlong(voxels, grid, Eigen::Matrix3d::Identity());
  for (const Eigen::Matrix3d& r : candidates) {
    const mesh::OrientedBox box = fitCubesAlong(voxels, grid, properRotation(r));
    if (volume(box) < volume(best) * (1.0 - 1e-9)) best = box;
  }
  return best;
}
}  // namespace

mesh::OrientedBox orientedVoxelBox(const std::vector<places::GlobalIndex>& voxels,
                                   const places::GridGeometry& grid) {
  // CGAL's search minimises the box of the centres, and heuristically; the box that matters
  // encloses the cubes, whose widening depends on the axes. Of CGAL's axes, the upright box's
  // and the grid's, keep the one whose enclosing box is smallest.
  const auto centres = centresOf(voxels, grid);
  return smallestBox(voxels, grid, {mesh::orientedBoundingBox(centres).rotation,
                                    mesh::uprightBoundingBox(centres).rotation});
}

mesh::OrientedBox uprightVoxelBox(const std::vector<places::GlobalIndex>& voxels,
                                  const places::GridGeometry& grid) {
  return smallestBox(voxels, grid, {mesh::uprightBoundingBox(centresOf(voxels, grid)).rotation});
}

std::map<std::string, double> meanClassProbabilities(const std::vector<SurfaceVoxel>& voxels,
                                                     const places::SemanticModel& model,
                                                     double min_listed_probability) {
  std::map<std::string, double> out;
  if (voxels.empty()) {
    out["other"] = 1.0;
    return out;
  }
  std::set<std::uint16_t> listed;
  for (const auto& v : voxels)
    for (std::uint16_t c : v.semantics.classes)
      if (c != places::SemanticVoxel::kNoClass && c < model.numClasses()) listed.insert(c);
  const double n = static_cast<double>(voxels.size());
  const std::uint16_t other = mesh::otherClass().value;
  double listed_sum = 0.0;
  for (std::uint16_t c : listed) {
    double sum = 0.0;
    for (const auto& v : voxels) sum += model.probability(v.semantics, c);
    const double mean = sum / n;
    if (c == other || mean < min_listed_probability) continue;
    out[std::string(mesh::className(mesh::ClassId{c}))] = mean;
    listed_sum += mean;
  }
  out["other"] = std::max(0.0, 1.0 - listed_sum);
  return out;
}

dsg::ObjectNodeAttributes makeObjectAttributes(const ObjectSummary& s) {
  namespace keys = dsg::layout::keys;
  dsg::ObjectNodeAttributes a;
  const mesh::ClassId cls{s.class_id};
  a.name = std::string(mesh::className(cls));
  a.semantic_label = s.class_id;
  const Eigen::Vector3d down(0.0, 0.0, -s.floor_extension_m);
  a.position = s.centroid() + (s.wall_extension + down) / 2;
  const mesh::OrientedBox box = extendBox(extendBox(s.obb, s.wall_extension), down);
  a.bounding_box.type = dsg::BoundingBox::Type::kObb;
  a.bounding_box.dimensions = 2.0 * box.half_extents_m;
  a.bounding_box.center = box.center;
  a.bounding_box.rotation = Eigen::Quaterniond(box.rotation).normalized();
  a.orientation = a.bounding_box.rotation;
  const auto rgb = mesh::classColor(cls);
  a.color = dsg::Color{rgb[0], rgb[1], rgb[2], 255};
  nlohmann::json probs = nlohmann::json::object();
  for (const auto& [name, p] : s.class_probabilities) probs[name] = p;
  a.metadata[keys::kClassProbabilities] = probs;
  const Eigen::Vector3d lo = s.aabb.min(), hi = s.aabb.max();
  a.metadata[keys::kAabb] = {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
  a.metadata[keys::kNumPoints] = s.num_points;
  return a;
}

}  // namespace dsgx::objects
