#include "utility_segments.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace dsgx::planner::detail {
namespace {

std::int64_t dot(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return static_cast<std::int64_t>(a.x()) * b.x() + static_cast<std::int64_t>(a.y()) * b.y() +
         static_cast<std::int64_t>(a.z()) * b.z();
}

// Whether integer point o lies within radius_v of the segment [0, d] (voxel units): its
// squared distance -- dot(o, o) or dot(o - d, o - d) beyond the ends, else |o x d|^2 / |d|^2,
// each an integer or an integer over dd in doubles -- compared with r2 = radius_v^2. Each
// comparison is monotonic in its integer, so it is the integer against a threshold computed
// once per segment: the same decisions as comparing the doubles, without a division per voxel.
class TubeTest {
 public:
  TubeTest(const Eigen::Vector3i& d, double r2) : d_(d), dd_(dot(d, d)) {
    end_max_ = static_cast<std::int64_t>(std::floor(r2));
    if (dd_ > 0) {
      const double dd = static_cast<double>(dd_);
      line_max_ = static_cast<std::int64_t>(std::floor(r2 * dd));
      while (static_cast<double>(line_max_ + 1) / dd <= r2) ++line_max_;
      while (line_max_ >= 0 && static_cast<double>(line_max_) / dd > r2) --line_max_;
    }
  }
  bool operator()(const Eigen::Vector3i& o) const {
    const std::int64_t od = dot(o, d_);
    if (dd_ == 0 || od <= 0) return dot(o, o) <= end_max_;
    if (od >= dd_) return dot(o - d_, o - d_) <= end_max_;
    // |o x d|^2 over |d|^2: the distance to the line, the foot lying inside the segment.
    const Eigen::Vector3i c(o.y() * d_.z() - o.z() * d_.y(), o.z() * d_.x() - o.x() * d_.z(),
                            o.x() * d_.y() - o.y() * d_.x());
    return dot(c, c) <= line_max_;
  }

 private:
  Eigen::Vector3i d_;
  std::int64_t dd_;
  std::int64_t end_max_ = -1;   // the largest k with double(k) <= r2
  std::int64_t line_max_ = -1;  // the largest k with double(k) / double(dd) <= r2
};

// Voxel lo + o as (block, linear) (GridGeometry::blockOf and linear), by shifts and masks
// when the block side is a power of two (an arithmetic shift is a floor division).
class VoxelAddress {
 public:
  VoxelAddress(const places::GlobalIndex& lo, const places::GridGeometry& g)
      : lo_(lo), n_(g.voxels_per_side),
        shift_(std::has_single_bit(static_cast<unsigned>(n_)) ? std::countr_zero(static_cast<unsigned>(n_)) : -1) {}
  VoxelRef operator()(const Eigen::Vector3i& o) const {
    const int x = lo_.x + o.x(), y = lo_.y + o.y(), z = lo_.z + o.z();
    const int bx = block(x), by = block(y), bz = block(z);
    const auto lx = static_cast<std::uint32_t>(x - bx * n_), ly = static_cast<std::uint32_t>(y - by * n_),
               lz = static_cast<std::uint32_t>(z - bz * n_);
    const auto n = static_cast<std::uint32_t>(n_);
    return {places::BlockIndex(bx, by, bz), lx + n * (ly + n * lz)};
  }

 private:
  int block(int v) const { return shift_ >= 0 ? v >> shift_ : places::detail::floorDiv(v, n_); }
  places::GlobalIndex lo_;
  int n_;
  int shift_;  // log2 of the side, or -1
};

// The voxels of `t` translated by `lo`, as (block, linear), in `t`'s order, into `out`.
void translate(const std::vector<Eigen::Vector3i>& t, const places::GlobalIndex& lo,
               const places::GridGeometry& g, std::vector<VoxelRef>& out) {
  const VoxelAddress address(lo, g);
  out.clear();
  out.reserve(t.size());
  for (const Eigen::Vector3i& o : t) out.push_back(address(o));
}

bool stillHolds(const SharedSegment& s, const BlockInterestCache& blocks) {
  if (s.read.empty()) return false;
  for (const auto& [record, generation] : s.read)
    if (blocks.generationNow(*record) != generation) return false;
  return true;
}

}  // namespace

void segmentSamples(const Eigen::Vector3i& d, std::vector<Eigen::Vector3i>& samples) {
  samples.clear();
  // The voxel holding 0.5 + d * i / steps (the first voxel's centre is 0.5), in integers:
  // floor((steps + 2 d i) / (2 steps)), kept per axis as quotient and remainder from step to
  // step (no division): the numerator grows by 2 d[a] < den per step (steps >= 4 |d[a]|),
  // so the quotient moves by at most one.
  const int steps = std::max(1, static_cast<int>(std::ceil(d.cast<double>().norm() / 0.25)));
  const std::int64_t den = 2 * static_cast<std::int64_t>(steps);
  std::int64_t rem[3] = {steps, steps, steps};  // numerator - quotient * den, in [0, den)
  Eigen::Vector3i v = Eigen::Vector3i::Zero();   // the quotients
  samples.reserve(static_cast<std::size_t>(d.cwiseAbs().sum()) + 1);
  for (std::int64_t i = 0; i <= steps; ++i) {
    if (samples.empty() || samples.back() != v) samples.push_back(v);
    for (int a = 0; a < 3; ++a) {
      rem[a] += 2 * static_cast<std::int64_t>(d[a]);
      if (rem[a] >= den) {
        rem[a] -= den;
        ++v[a];
      } else if (rem[a] < 0) {
        rem[a] += den;
        --v[a];
      }
    }
  }
}

std::vector<Eigen::Vector3i> segmentSamples(const Eigen::Vector3i& d) {
  std::vector<Eigen::Vector3i> samples;
  segmentSamples(d, samples);
  return samples;
}

namespace {

// Per row (y, z), the run of x whose points lie within radius_v + 1/4 of the segment's
// infinite line (a quadratic in x), widened by a voxel each side: every voxel of the tube
// (within radius_v of the segment, so of the line) is in it, with a margin far beyond the
// rounding of the doubles; the exact test still decides each voxel.
class LineRows {
 public:
  LineRows(const Eigen::Vector3i& d, double radius_v)
      : d_(d.cast<double>()), dd_(d_.squaredNorm()), r2_((radius_v + 0.25) * (radius_v + 0.25)) {
    along_x_ = dd_ == 0.0 || (d_.y() == 0.0 && d_.z() == 0.0);
    if (along_x_) return;
    // The quadratic's coefficients' factors, once per segment (multiplications per row, no
    // division: the run is widened by a voxel each side, far beyond their rounding).
    inv_dd_ = 1.0 / dd_;
    const double a = (d_.y() * d_.y() + d_.z() * d_.z()) * inv_dd_;
    four_a_ = 4.0 * a;
    inv_2a_ = 1.0 / (2.0 * a);
    b_per_s_ = -2.0 * d_.x() * inv_dd_;
  }
  // [x0, x1] cut to the run (x0 > x1: none).
  std::pair<int, int> run(int y, int z, int x0, int x1) const {
    if (along_x_) return {x0, x1};  // the line along x
    // |p|^2 - (p.d)^2 / dd <= r2 for p = (x, y, z): a x^2 + b x + c <= 0, a > 0.
    const double s = y * d_.y() + z * d_.z();
    const double b = b_per_s_ * s;
    const double c = static_cast<double>(y) * y + static_cast<double>(z) * z - s * s * inv_dd_ - r2_;
    const double disc = b * b - four_a_ * c;
    if (disc < 0.0) return {1, 0};
    const double root = std::sqrt(disc);
    const double lo = std::floor((-b - root) * inv_2a_) - 1.0;
    const double hi = std::ceil((-b + root) * inv_2a_) + 1.0;
    return {std::max(x0, static_cast<int>(std::max(lo, static_cast<double>(x0)))),
            std::min(x1, static_cast<int>(std::min(hi, static_cast<double>(x1))))};
  }

 private:
  Eigen::Vector3d d_;
  double dd_;
  double r2_;
  bool along_x_ = true;
  double inv_dd_ = 0.0, four_a_ = 0.0, inv_2a_ = 0.0, b_per_s_ = 0.0;
};

constexpr std::pair<int, int> kNoRun{std::numeric_limits<int>::max(), std::numeric_limits<int>::min()};
constexpr int kShortRun = 4;  // runs of at most this many voxels are not cut

// Calls visit(o) for each voxel o of the tube: in z, y, x order when `ordered`, else rows in
// the order the samples reach them (a mask needs no order).
template <typename Visit>
void forEachTubeVoxel(const Eigen::Vector3i& d, double radius_v,
                      const std::vector<Eigen::Vector3i>& samples, TubeRows& rows, bool ordered,
                      Visit&& visit) {
  // A point of the segment is within 1/8 voxel of a sample, and a sample within 1/2 voxel
  // (per axis) of its sample voxel, so a voxel of the tube is within w = radius_v + 5/8 voxels
  // (per axis) of a sample voxel. Per row (y, z) of the bounding box, those candidates form
  // one run of x (the sample voxels near a row are consecutive along the line, a step apart
  // in x): only they are tested. Only the rows the samples reach are visited (a diagonal
  // line's box has ~|d|^2 rows, the line ~|d|), and only they are reset afterwards.
  const int w = static_cast<int>(std::floor(radius_v + 0.625 + 1e-9));
  const Eigen::Vector3i lo = d.cwiseMin(Eigen::Vector3i::Zero()) - Eigen::Vector3i::Constant(w);
  const Eigen::Vector3i hi = d.cwiseMax(Eigen::Vector3i::Zero()) + Eigen::Vector3i::Constant(w);
  const int ny = hi.y() - lo.y() + 1, nz = hi.z() - lo.z() + 1;
  const std::size_t cells = static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  if (rows.runs.size() < cells) rows.runs.resize(cells, kNoRun);
  rows.touched.clear();
  for (const Eigen::Vector3i& v : samples)
    for (int z = v.z() - w; z <= v.z() + w; ++z)
      for (int y = v.y() - w; y <= v.y() + w; ++y) {
        const std::size_t k = static_cast<std::size_t>(y - lo.y()) +
                              static_cast<std::size_t>(ny) * static_cast<std::size_t>(z - lo.z());
        auto& [x0, x1] = rows.runs[k];
        if (x0 > x1) rows.touched.push_back(static_cast<std::uint32_t>(k));
        x0 = std::min(x0, v.x() - w);
        x1 = std::max(x1, v.x() + w);
      }
  if (ordered) std::sort(rows.touched.begin(), rows.touched.end());
  const TubeTest inTube(d, radius_v * radius_v);
  const LineRows line(d, radius_v);
  Eigen::Vector3i o;
  for (const std::uint32_t k : rows.touched) {
    o.y() = lo.y() + static_cast<int>(k % static_cast<std::uint32_t>(ny));
    o.z() = lo.z() + static_cast<int>(k / static_cast<std::uint32_t>(ny));
    // A short run is tested whole (its cut would cost more than the tests it saves).
    const auto [r0, r1] = rows.runs[k];
    const auto [x0, x1] = r1 - r0 < kShortRun ? std::pair<int, int>(r0, r1) : line.run(o.y(), o.z(), r0, r1);
    rows.runs[k] = kNoRun;
    for (o.x() = x0; o.x() <= x1; ++o.x())
      if (inTube(o)) visit(o);
  }
}

// The tube of the segment from `lo` by `d` as block masks, straight from the test (no list).
BlockMasks tubeMasks(const places::GlobalIndex& lo, const Eigen::Vector3i& d, double radius_v,
                     const std::vector<Eigen::Vector3i>& samples, TubeRows& rows,
                     const places::GridGeometry& g, MaskBuilder& builder) {
  const auto n = static_cast<std::size_t>(g.voxels_per_side);
  const VoxelAddress address(lo, g);
  builder.begin(n * n * n);
  forEachTubeVoxel(d, radius_v, samples, rows, false, [&](const Eigen::Vector3i& o) {
    const VoxelRef r = address(o);
    builder.add(r.first, r.second);
  });
  return builder.finish();
}

}  // namespace

void segmentTube(const Eigen::Vector3i& d, double radius_v,
                 const std::vector<Eigen::Vector3i>& samples, TubeRows& rows,
                 std::vector<Eigen::Vector3i>& tube) {
  tube.clear();
  forEachTubeVoxel(d, radius_v, samples, rows, true, [&](const Eigen::Vector3i& o) { tube.push_back(o); });
}

std::vector<Eigen::Vector3i> segmentTube(const Eigen::Vector3i& d, double radius_v,
                                         const std::vector<Eigen::Vector3i>& samples) {
  TubeRows rows;
  std::vector<Eigen::Vector3i> tube;
  segmentTube(d, radius_v, samples, rows, tube);
  return tube;
}

SegmentTemplate segmentTemplate(const Eigen::Vector3i& d, double radius_v) {
  SegmentTemplate t;
  t.samples = segmentSamples(d);
  t.tube = segmentTube(d, radius_v, t.samples);
  return t;
}

SegmentKey segmentKey(const places::GlobalIndex& p, const places::GlobalIndex& q) {
  return q < p ? SegmentKey{q, p} : SegmentKey{p, q};
}

void SegmentCache::beginUpdate(bool full) {
  ++stamp_;
  if (full) ++updates_;
  checks_ = 0;
  built_ = 0;
}

std::shared_ptr<SharedSegment> SegmentCache::get(const SegmentKey& key, double radius_m,
                                                 const places::GridGeometry& geometry,
                                                 BlockInterestCache& blocks) {
  if (2 * (entries_.size() + 1) > index_.size()) reindex(std::max<std::size_t>(1024, 2 * index_.size()));
  Slot& slot = index_[slotOf(key)];
  if (slot.entry == kEmpty) {
    slot = {static_cast<std::uint32_t>(hashOf(key) >> 32), static_cast<std::uint32_t>(entries_.size())};
    entries_.push_back({key, std::make_shared<SharedSegment>()});
    entries_.back().segment->key = key;
  }
  std::shared_ptr<SharedSegment> s = entries_[slot.entry].segment;
  refresh(*s, radius_m, geometry, blocks);
  return s;
}

std::uint64_t SegmentCache::hashOf(const SegmentKey& key) {
  // The key's hash mixed (splitmix64's finaliser) so that its low bits pick the slot.
  std::uint64_t h = SegmentKeyHash()(key);
  h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ULL;
  h = (h ^ (h >> 27)) * 0x94D049BB133111EBULL;
  return h ^ (h >> 31);
}

std::size_t SegmentCache::slotOf(const SegmentKey& key) const {
  const std::uint64_t h = hashOf(key);
  const auto tag = static_cast<std::uint32_t>(h >> 32);
  const std::size_t mask = index_.size() - 1;
  for (std::size_t i = h & mask;; i = (i + 1) & mask)
    if (index_[i].entry == kEmpty || (index_[i].tag == tag && entries_[index_[i].entry].key == key))
      return i;
}

void SegmentCache::reindex(std::size_t capacity) {
  index_.assign(capacity, Slot{});
  const std::size_t mask = capacity - 1;
  for (std::size_t e = 0; e < entries_.size(); ++e) {
    // Keys are distinct: the first free slot of the probe sequence.
    const std::uint64_t h = hashOf(entries_[e].key);
    std::size_t i = h & mask;
    while (index_[i].entry != kEmpty) i = (i + 1) & mask;
    index_[i] = {static_cast<std::uint32_t>(h >> 32), static_cast<std::uint32_t>(e)};
  }
}

void SegmentCache::clear() {
  entries_.clear();
  index_.clear();
}

void SegmentCache::refresh(SharedSegment& s, double radius_m,
                           const places::GridGeometry& geometry, BlockInterestCache& blocks) {
  s.used = updates_;
  if (!s.built) {
    s.radius_m = radius_m;
    s.built = true;
    ++built_;
  } else if (s.radius_m != radius_m) {
    throw std::logic_error("utility: a potential-edge segment asked for at another tube radius");
  }
  if (s.checked != stamp_) {
    s.checked = stamp_;
    if (!stillHolds(s, blocks)) {
      ++checks_;
      sample(s.key, geometry);
      // The records of the last check are those of the line's first blocks: taken again
      // without a look-up.
      held_.swap(s.read);
      s.read.clear();
      std::size_t blocks_read = 0;
      for (std::size_t k = 0; k < samples_.size(); ++k)
        blocks_read += k == 0 || !(samples_[k].first == samples_[k - 1].first) ? 1 : 0;
      s.read.reserve(blocks_read);
      s.blocked = false;
      for (auto first = samples_.cbegin(); first != samples_.cend() && !s.blocked;) {
        const places::BlockIndex block = first->first;
        auto last = first;
        while (last != samples_.cend() && last->first == block) ++last;
        const std::span<const VoxelRef> voxels(first, last);
        const std::size_t i = s.read.size();
        BlockInterestCache::GenerationRef generation;
        if (i < held_.size() && held_[i].first->block == block) {
          generation = std::move(held_[i].first);
          s.blocked = blocks.anySettledOccupied(*generation, voxels);
        } else {
          s.blocked = blocks.anySettledOccupied(block, voxels, generation);
        }
        const std::uint64_t value = generation->value;
        s.read.emplace_back(std::move(generation), value);
        first = last;
      }
      held_.clear();
    }
  }
  if (!s.blocked && !s.has_tube) {
    const Eigen::Vector3i d = (s.key.hi - s.key.lo).vec();
    sampleOffsets(s.key);
    s.tube = tubeMasks(s.key.lo, d, radius_m / geometry.voxel_size_m, raw_samples_, rows_,
                       geometry, tube_masks_);
    s.has_tube = true;
  }
}

void SegmentCache::sampleOffsets(const SegmentKey& key) {
  if (raw_valid_ && raw_key_ == key) return;
  segmentSamples((key.hi - key.lo).vec(), raw_samples_);
  raw_key_ = key;
  raw_valid_ = true;
}

void SegmentCache::sample(const SegmentKey& key, const places::GridGeometry& geometry) {
  sampleOffsets(key);
  translate(raw_samples_, key.lo, geometry, samples_);
}

void SegmentCache::endUpdate() {
  // A sweep every kKeepUpdates updates: an entry lives kKeepUpdates to 2 kKeepUpdates - 1
  // updates after its last use.
  if (updates_ % kKeepUpdates != 0) return;
  std::erase_if(entries_, [this](const Entry& e) {
    return e.segment.use_count() == 1 && updates_ - e.segment->used >= kKeepUpdates;
  });
  // The index at most a quarter full after the sweep, at least half empty before the next.
  std::size_t capacity = 1024;
  while (capacity < 4 * entries_.size()) capacity *= 2;
  reindex(capacity);
}

}  // namespace dsgx::planner::detail
