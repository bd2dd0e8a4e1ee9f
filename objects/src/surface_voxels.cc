#include "dsgx/objects/surface_voxels.h"

#include <cmath>

#include "dsgx/mesh/labels.h"

namespace dsgx::objects {

SurfaceFilter::SurfaceFilter(const ObjectsConfig& config, const places::VoxelMap& map)
    : object_class_(map.semanticModel().numClasses(), false),
      band_m_(static_cast<float>(config.surface_band_voxels * map.config().voxel_size_m)),
      min_observations_(static_cast<std::uint16_t>(config.min_observations)),
      min_probability_(config.min_class_probability) {
  for (std::size_t c = 0; c < object_class_.size() && c < mesh::classCount(); ++c)
    object_class_[c] = !mesh::isStructure(mesh::ClassId{static_cast<std::uint16_t>(c)});
  for (const std::string& name : config.ignored_classes) {
    const mesh::ClassId id = mesh::classFromName(name);
    if (id.value < object_class_.size()) object_class_[id.value] = false;
  }
}

namespace {

// Whether a 6-neighbour of voxel `v` (linear index `i` in block `tsdf`) was observed with a
// TSDF of the other sign: the surface passes between the two centres.
bool besideZeroCrossing(const places::VoxelMap& map, const places::Block<places::TsdfVoxel>& tsdf,
                        const places::VoxelIndex& v, float distance_m) {
  const places::GridGeometry& g = map.geometry();
  const int n = g.voxels_per_side;
  static constexpr int kSteps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& s : kSteps) {
    const places::VoxelIndex w(v.x + s[0], v.y + s[1], v.z + s[2]);
    const places::TsdfVoxel* t = nullptr;
    if (w.x >= 0 && w.y >= 0 && w.z >= 0 && w.x < n && w.y < n && w.z < n)
      t = &tsdf.voxel(g.linear(w));
    else
      t = map.tsdf().findVoxel(g.globalOf(tsdf.index(), places::VoxelIndex(0, 0, 0)) +
                               places::GlobalIndex(w.x, w.y, w.z));
    if (t && t->weight > 0.0f && ((t->distance_m < 0.0f) != (distance_m < 0.0f))) return true;
  }
  return false;
}

}  // namespace

void SurfaceFilter::collect(const places::VoxelMap& map, const places::BlockIndex& b,
                            std::vector<SurfaceVoxel>& out) const {
  const auto* sem = map.semantics().findBlock(b);
  const auto* tsdf = map.tsdf().findBlock(b);
  if (!sem || !tsdf) return;
  const places::GridGeometry& g = map.geometry();
  const places::SemanticModel& model = map.semanticModel();
  const std::size_t n = sem->voxels().size();
  for (std::size_t i = 0; i < n; ++i) {
    const places::SemanticVoxel& s = sem->voxel(i);
    if (s.observations < min_observations_) continue;
    const places::TsdfVoxel& t = tsdf->voxel(i);
    if (!(t.weight > 0.0f)) continue;
    const std::uint16_t c = model.mapClass(s);
    if (!objectClass(c) || model.probability(s, c) < min_probability_) continue;
    const places::VoxelIndex v = g.fromLinear(i);
    if (!(std::abs(t.distance_m) < band_m_) && !besideZeroCrossing(map, *tsdf, v, t.distance_m))
      continue;
    out.push_back({g.globalOf(b, v), c, s});
  }
}

}  // namespace dsgx::objects
