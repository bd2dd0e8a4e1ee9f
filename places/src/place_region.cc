// The active region of one place update and the GVD index behind it (see place_region.h).
#include "place_region.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace dsgx::places::place_detail {

namespace {

void rebuild(PlaceIndex& index, const Gvd& gvd, const GridGeometry& geo) {
  index.gvd_cells.clear();
  index.gvd_count = 0;
  gvd.forEach([&](const GvdVoxelInfo& v) {
    index.gvd_cells[geo.blockOf(v.index)].insert(v.index);
    ++index.gvd_count;
  });
}

// Distance from p to the block's axis-aligned box [m].
double distanceToCell(const GridGeometry& geo, const BlockIndex& b, const Eigen::Vector3d& p) {
  const double side = geo.blockSizeM();
  const Eigen::Vector3d lo = side * Eigen::Vector3d(b.x, b.y, b.z);
  const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(side);
  return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
}

// FNV-1a over each GVD voxel's index, distance bits and basis count (sorted order). A cell is
// one ESDF block: its voxels are read from the block, looked up once.
std::uint64_t signature(const BlockIndex& cell, const CellVoxels& voxels, const Layer<EsdfVoxel>& esdf) {
  const GridGeometry& geo = esdf.geometry();
  const Block<EsdfVoxel>* block = esdf.findBlock(cell);
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) {
      h ^= (v >> (8 * i)) & 0xFFu;
      h *= 1099511628211ull;
    }
  };
  for (const GlobalIndex& g : voxels) {
    const EsdfVoxel* e = block ? &block->voxel(geo.linear(geo.voxelOf(g))) : nullptr;
    std::uint32_t bits = 0;
    if (e) std::memcpy(&bits, &e->distance_m, sizeof bits);
    mix(static_cast<std::uint32_t>(g.x));
    mix(static_cast<std::uint32_t>(g.y));
    mix(static_cast<std::uint32_t>(g.z));
    mix(bits);
    mix(e ? e->num_basis_points : 0u);
  }
  return h;
}

// Re-signs a cell; true when its signature changed.
bool resign(PlaceIndex& index, const BlockIndex& cell, const Layer<EsdfVoxel>& esdf) {
  const auto it = index.gvd_cells.find(cell);
  if (it == index.gvd_cells.end()) return index.signatures.erase(cell) != 0;
  const std::uint64_t s = signature(cell, it->second, esdf);
  auto [slot, inserted] = index.signatures.try_emplace(cell, s);
  if (inserted) return true;
  if (slot->second == s) return false;
  slot->second = s;
  return true;
}

}  // namespace

void addPendingFootprint(PlaceIndex& index, const GridGeometry& geo, int max_drop_voxels) {
  const double vs = geo.voxel_size_m;
  for (const auto& [centre, radius_m] : index.pending_footprint) {
    // The floor voxel just under the surface the robot stands on; every column whose centre
    // lies within the disk, and the centre's own column.
    const GlobalIndex mid = geo.globalIndexOf(centre - Eigen::Vector3d(0.0, 0.0, 0.5 * vs));
    const int r = static_cast<int>(std::ceil(radius_m / vs));
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const GlobalIndex f(mid.x + dx, mid.y + dy, mid.z);
        const Eigen::Vector3d c = geo.centerOf(f);
        const bool own = dx == 0 && dy == 0;
        if (!own && (c.head<2>() - centre.head<2>()).norm() > radius_m) continue;
        if (!index.footprint.insert(f).second || max_drop_voxels <= 0) continue;
        const BlockIndex lo = geo.blockOf(GlobalIndex(f.x, f.y, f.z + 1));
        const BlockIndex hi = geo.blockOf(GlobalIndex(f.x, f.y, f.z + max_drop_voxels));
        for (int z = lo.z; z <= hi.z; ++z) index.footprint_cells.insert(BlockIndex(lo.x, lo.y, z));
      }
  }
  index.pending_footprint.clear();
}

std::vector<BlockIndex> cellsNear(const PlaceIndex& index, const GridGeometry& geo,
                                  const Eigen::Vector3d& p, double radius_m) {
  std::vector<BlockIndex> out;
  const BlockIndex lo = geo.blockOf(geo.globalIndexOf(p - Eigen::Vector3d::Constant(radius_m)));
  const BlockIndex hi = geo.blockOf(geo.globalIndexOf(p + Eigen::Vector3d::Constant(radius_m)));
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const BlockIndex b(x, y, z);
        if (!index.gvd_cells.count(b) && !index.place_cells.count(b)) continue;
        if (distanceToCell(geo, b, p) <= radius_m) out.push_back(b);
      }
  return out;
}

RegionPlan planRegion(PlaceIndex& index, const Gvd& gvd, const Layer<EsdfVoxel>& esdf,
                      const Eigen::Vector3d* sensor_m, double radius_m) {
  const GridGeometry& geo = esdf.geometry();
  RegionPlan plan;
  std::set<BlockIndex> changed;
  std::set<dsg::NodeId> dirty;
  for (const GlobalIndex& g : gvd.removed()) {
    const BlockIndex cell = geo.blockOf(g);
    changed.insert(cell);
    const auto it = index.gvd_cells.find(cell);
    if (it != index.gvd_cells.end() && it->second.erase(g)) {
      --index.gvd_count;
      if (it->second.empty()) index.gvd_cells.erase(it);
    }
    if (const dsg::NodeId label = index.labels.get(g)) dirty.insert(label);
  }
  for (const GlobalIndex& g : gvd.added()) {
    const BlockIndex cell = geo.blockOf(g);
    changed.insert(cell);
    if (index.gvd_cells[cell].insert(g)) ++index.gvd_count;
  }
  if (index.gvd_count != gvd.size()) {
    rebuild(index, gvd, geo);
    plan.resynced = true;
  }
  if (!sensor_m || plan.resynced) {
    index.signatures.clear();
    for (const auto& [cell, voxels] : index.gvd_cells) changed.insert(cell);
    for (const auto& [cell, ids] : index.place_cells) changed.insert(cell);
  } else {
    plan.window = cellsNear(index, geo, *sensor_m, radius_m);
    for (const BlockIndex& cell : plan.window)
      if (resign(index, cell, esdf)) changed.insert(cell);
  }
  // Cells above floor the robot newly stood on: their clusters' support may have changed.
  for (const BlockIndex& cell : index.footprint_cells)
    if (index.gvd_cells.count(cell) || index.place_cells.count(cell)) changed.insert(cell);
  index.footprint_cells.clear();
  // The window's cells are signed already (nothing changed since): sign the others.
  const std::unordered_set<BlockIndex, BlockIndexHash> signed_now(plan.window.begin(), plan.window.end());
  for (const BlockIndex& cell : changed)
    if (!signed_now.count(cell)) resign(index, cell, esdf);

  // Places holding a voxel in a changed cell, or owned by one, are re-extracted: their owner
  // cells join the region.
  plan.cells = changed;
  for (const BlockIndex& cell : changed) {
    if (const auto it = index.gvd_cells.find(cell); it != index.gvd_cells.end())
      for (const GlobalIndex& g : it->second)
        if (const dsg::NodeId label = index.labels.get(g)) dirty.insert(label);
    if (const auto it = index.place_cells.find(cell); it != index.place_cells.end())
      dirty.insert(it->second.begin(), it->second.end());
  }
  for (const dsg::NodeId id : dirty) plan.cells.insert(index.places.at(id).cell);
  for (const BlockIndex& cell : plan.cells) {
    const auto it = index.place_cells.find(cell);
    if (it == index.place_cells.end()) continue;
    plan.old_places.insert(plan.old_places.end(), it->second.begin(), it->second.end());
  }
  std::sort(plan.old_places.begin(), plan.old_places.end());
  plan.old_set.insert(plan.old_places.begin(), plan.old_places.end());
  return plan;
}

}  // namespace dsgx::places::place_detail
