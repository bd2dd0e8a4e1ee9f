#include "dsgx/places/tsdf_integrator.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "block_selection.h"
#include "projection.h"

namespace dsgx::places {

namespace {

using detail::Projection;

// Everything a block task reads; shared read-only by all tasks.
struct Context {
  const Projection* proj;
  const render::Frame* frame;
  const SemanticModel* semantics;
  GridGeometry geometry;
  float trunc = 0, eps = 0, inv_dropoff = 0, max_weight = 0, hit_band = 0;
  float hit = 0, miss = 0, lo_min = 0, lo_max = 0;
  float free_log_odds = 0;  // MapConfig::free_space_max_log_odds
  bool use_semantics = false;
};

struct BlockResult {
  std::uint32_t updated_voxels = 0;
  std::uint32_t semantic_updates = 0;
  bool needs_semantic_block = false;
};

void fuseTsdf(const Context& c, TsdfVoxel& t, float sdf, float w, const std::uint8_t* rgb) {
  const float s = std::min(sdf, c.trunc);
  const float w_old = t.weight;
  const float w_new = w_old + w;
  t.distance_m = (t.distance_m * w_old + s * w) / w_new;
  if (rgb && std::abs(sdf) < c.trunc) {
    // Running mean; an all-zero colour is "no colour yet" (a truly black surface stays black).
    const bool empty = t.color[0] == 0 && t.color[1] == 0 && t.color[2] == 0;
    const float a = empty ? 1.0f : w / w_new;
    for (int i = 0; i < 3; ++i)
      t.color[i] = static_cast<std::uint8_t>(
          std::lround(static_cast<float>(t.color[i]) + a * (rgb[i] - static_cast<float>(t.color[i]))));
  }
  t.weight = std::min(w_new, c.max_weight);
}

void fuseOccupancy(const Context& c, OccupancyVoxel& o, float delta) {
  o.log_odds = std::clamp(o.log_odds + delta, c.lo_min, c.lo_max);
  o.observed = true;
}

// One measurement of one voxel: TSDF and occupancy, kept consistent. Behind the surface
// (sdf < -hit band) the TSDF only infers that the surface is thick; a voxel the occupancy map
// holds as observed free (log-odds below free_log_odds: rays went through it more often than
// they ended in it) takes no such inference, and the moment a miss makes it free its TSDF
// restarts from that free-space measurement, dropping what was inferred before. Without this,
// a thin wall seen from the far side writes negative distances into the free space up to the
// truncation behind it, and the ESDF puts sites there (apartment_2bed: the corridor beside a
// 6 cm wall). Returns whether the voxel changed.
bool fuseGeometry(const Context& c, TsdfVoxel& t, OccupancyVoxel& o, float sdf,
                  const std::uint8_t* rgb) {
  const bool behind = sdf < -c.hit_band;
  if (behind && o.observed && o.log_odds < c.free_log_odds) return false;
  bool changed = false;
  if (sdf > c.hit_band) {
    const bool was_free = o.observed && o.log_odds < c.free_log_odds;
    fuseOccupancy(c, o, c.miss);
    if (!was_free && o.log_odds < c.free_log_odds && t.distance_m < 0.0f) t = TsdfVoxel{};
    changed = true;
  } else if (!behind) {
    fuseOccupancy(c, o, c.hit);
    changed = true;
  }
  const float w = sdf < -c.eps ? (c.trunc + sdf) * c.inv_dropoff : 1.0f;
  if (w > 0.0f) {
    fuseTsdf(c, t, sdf, w, rgb);
    changed = true;
  }
  return changed;
}

// Integrates the frame into one block. `geometry` = update TSDF and occupancy; semantics are
// fused when `sem` is set, and otherwise only reported as needed.
BlockResult integrateBlock(const Context& c, Block<TsdfVoxel>& tsdf, Block<OccupancyVoxel>& occ,
                           Block<SemanticVoxel>* sem, bool geometry) {
  const Projection& p = *c.proj;
  const render::Frame& f = *c.frame;
  const int n = c.geometry.voxels_per_side;
  const float vs = static_cast<float>(c.geometry.voxel_size_m);
  const BlockIndex b = tsdf.index();
  const Eigen::Vector3d first = c.geometry.centerOf(c.geometry.globalOf(b, VoxelIndex(0, 0, 0)));
  const Eigen::Vector3f p0 = p.toSensor(first);
  const Eigen::Vector3f ax = p.R_sw.col(0) * vs, ay = p.R_sw.col(1) * vs, az = p.R_sw.col(2) * vs;
  const bool has_rgb = !f.rgb.empty();
  const bool has_class = c.use_semantics && !f.class_id.empty();
  BlockResult r;
  std::size_t i = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y) {
      const Eigen::Vector3f row = p0 + static_cast<float>(y) * ay + static_cast<float>(z) * az;
      for (int x = 0; x < n; ++x, ++i) {
        const Eigen::Vector3f q = row + static_cast<float>(x) * ax;
        if (q.z() < p.min_z) continue;
        const float inv_z = 1.0f / q.z();
        const float u = p.fx * q.x() * inv_z + p.cx;
        const float v = p.fy * q.y() * inv_z + p.cy;
        if (!(u >= 0.0f && v >= 0.0f && u < static_cast<float>(p.width) &&
              v < static_cast<float>(p.height)))
          continue;
        const std::size_t pix = static_cast<std::size_t>(v) * p.width + static_cast<std::size_t>(u);
        float d = f.depth_m[pix];
        const bool surface = p.isSurface(d);
        if (!surface) {
          if (!p.clearsToMax(d)) continue;
          d = p.max_z;
        }
        if (q.z() > d + c.trunc) continue;
        const float sdf = (d - q.z()) * std::sqrt(q.squaredNorm()) * inv_z;
        if (sdf < -c.trunc || (!surface && sdf <= c.trunc)) continue;
        if (geometry) r.updated_voxels += fuseGeometry(c, tsdf.voxel(i), occ.voxel(i), sdf,
                                                       has_rgb && surface ? &f.rgb[3 * pix] : nullptr)
                                              ? 1 : 0;
        if (has_class && surface && sdf <= c.trunc) {
          const std::uint16_t cls = f.class_id[pix];
          if (cls == render::Frame::kNoClass) continue;
          if (!sem) {
            r.needs_semantic_block = true;
            continue;
          }
          c.semantics->update(sem->voxel(i), cls);
          ++r.semantic_updates;
        }
      }
    }
  return r;
}

Context makeContext(const VoxelMap& map, const Projection& proj, const render::Frame& frame) {
  const MapConfig& cfg = map.config();
  Context c{&proj, &frame, &map.semanticModel(), map.geometry()};
  const float vs = static_cast<float>(cfg.voxel_size_m);
  c.trunc = static_cast<float>(map.truncationM());
  c.eps = std::min(vs, 0.5f * c.trunc);
  c.inv_dropoff = 1.0f / (c.trunc - c.eps);
  c.max_weight = static_cast<float>(cfg.max_weight);
  c.hit_band = static_cast<float>(cfg.occupancy_hit_band_voxels) * vs;
  c.hit = static_cast<float>(cfg.occupancy_hit_log_odds);
  c.miss = static_cast<float>(cfg.occupancy_miss_log_odds);
  c.lo_min = static_cast<float>(cfg.occupancy_min_log_odds);
  c.lo_max = static_cast<float>(cfg.occupancy_max_log_odds);
  c.free_log_odds = static_cast<float>(cfg.free_space_max_log_odds);
  c.use_semantics = cfg.integrate_semantics;
  return c;
}

struct Slot {
  BlockIndex index;
  Block<TsdfVoxel>* tsdf = nullptr;
  Block<OccupancyVoxel>* occ = nullptr;
  Block<SemanticVoxel>* sem = nullptr;
  bool new_block = false;
  bool new_sem = false;
  BlockResult result;
};

template <typename F>
void forEachSlot(std::vector<Slot*>& slots, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, slots.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) f(*slots[i]);
                    });
}

template <typename V>
void markUpdated(Block<V>* b) {
  if (!b) return;
  b->updated = true;
  ++b->generation;
}

}  // namespace

IntegrationStats integrateFrame(VoxelMap& map, const render::Frame& frame, core::Timings* timings) {
  core::ScopedTimer timer(timings, "places/tsdf_integrate");
  const Projection proj(frame, map.config());
  const detail::DepthTiles tiles(frame, proj);
  const Context ctx = makeContext(map, proj, frame);
  const std::vector<BlockIndex> selected = detail::selectBlocks(map, proj, tiles);

  std::vector<Slot> slots(selected.size());
  std::vector<Slot*> all;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    Slot& s = slots[i];
    s.index = selected[i];
    s.new_block = map.tsdf().findBlock(s.index) == nullptr;
    s.tsdf = &map.tsdf().allocateBlock(s.index);
    s.occ = &map.occupancy().allocateBlock(s.index);
    s.sem = map.semantics().findBlock(s.index);
    all.push_back(&s);
  }
  forEachSlot(all, [&](Slot& s) { s.result = integrateBlock(ctx, *s.tsdf, *s.occ, s.sem, true); });

  // Second pass, only for blocks that met their first labelled surface voxels.
  std::vector<Slot*> need_sem;
  for (Slot& s : slots)
    if (s.result.needs_semantic_block) {
      s.sem = &map.semantics().allocateBlock(s.index);
      s.new_sem = true;
      need_sem.push_back(&s);
    }
  forEachSlot(need_sem, [&](Slot& s) {
    s.result.semantic_updates = integrateBlock(ctx, *s.tsdf, *s.occ, s.sem, false).semantic_updates;
  });

  IntegrationStats stats;
  stats.candidate_blocks = slots.size();
  for (Slot& s : slots) {
    const bool changed = s.result.updated_voxels > 0 || s.result.semantic_updates > 0;
    if (!changed && s.new_block) {
      map.tsdf().removeBlock(s.index);
      map.occupancy().removeBlock(s.index);
      if (s.new_sem) map.semantics().removeBlock(s.index);
      continue;
    }
    if (!changed) continue;
    markUpdated(s.tsdf);
    markUpdated(s.occ);
    if (s.result.semantic_updates > 0) markUpdated(s.sem);
    ++stats.updated_blocks;
    stats.updated_voxels += s.result.updated_voxels;
    stats.semantic_updates += s.result.semantic_updates;
  }
  return stats;
}

}  // namespace dsgx::places
