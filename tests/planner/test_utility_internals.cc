// The utility's private building blocks (planner/src/utility_segments.h, utility_regions.h,
// utility_block_masks.h, utility_region_voxels.h) against brute force: a segment's tube
// template against a scan of its whole bounding box, the cache's translated tubes against a
// scan in global coordinates (across block boundaries, wherever the segment lies), a sphere's
// range of squared radii with the same voxels against a scan of its box, voxel masks (from
// sorted voxels and from the builder) against the voxels they came from, a region's
// incrementally ORed voxels against the plain union of its lists through random sequences of
// lists coming and going, a block part's entropy from masks against a sum voxel by voxel; the
// centre line's samples against their closed form; the place inputs kept across updates
// (PlaceRegionCache) against placeRegions built afresh.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/places/layer.h"
#include "utility_inputs.h"
#include "utility_block_masks.h"
#include "utility_blocks.h"
#include "utility_region_voxels.h"
#include "utility_segments.h"

namespace dsgx::planner::detail {
namespace {

// Exact squared distance from integer point o to the segment [0, d] (voxel units).
double squaredDistance(const Eigen::Vector3i& o, const Eigen::Vector3i& d) {
  const Eigen::Vector3d x = o.cast<double>(), dv = d.cast<double>();
  const double l2 = dv.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp(x.dot(dv) / l2, 0.0, 1.0) : 0.0;
  return (x - t * dv).squaredNorm();
}

TEST(SegmentTemplate, TubeEqualsAScanOfTheBoundingBox) {
  std::mt19937 rng(3);
  for (int it = 0; it < 400; ++it) {
    Eigen::Vector3i d(static_cast<int>(rng() % 61) - 30, static_cast<int>(rng() % 61) - 30,
                      static_cast<int>(rng() % 21) - 10);
    if (it < 3) d = Eigen::Vector3i(it, 0, 0);  // a point, and a unit step
    // Radii off the exact ties (the reference is in doubles, the template in integers).
    const double radius = 0.013 + 0.25 * static_cast<double>(rng() % 12);
    const SegmentTemplate t = segmentTemplate(d, radius);
    std::vector<Eigen::Vector3i> expected;
    const int r = static_cast<int>(std::ceil(radius));
    const Eigen::Vector3i lo = d.cwiseMin(Eigen::Vector3i::Zero()).array() - r;
    const Eigen::Vector3i hi = d.cwiseMax(Eigen::Vector3i::Zero()).array() + r;
    Eigen::Vector3i o;
    for (o.z() = lo.z(); o.z() <= hi.z(); ++o.z())
      for (o.y() = lo.y(); o.y() <= hi.y(); ++o.y())
        for (o.x() = lo.x(); o.x() <= hi.x(); ++o.x())
          if (squaredDistance(o, d) <= radius * radius) expected.push_back(o);
    ASSERT_EQ(t.tube, expected) << "d = " << d.transpose() << ", radius " << radius;
    ASSERT_FALSE(t.samples.empty());
    EXPECT_EQ(t.samples.front(), Eigen::Vector3i::Zero());
    EXPECT_EQ(t.samples.back(), d);
  }
}

// The tube's integer thresholds against the squared distance in doubles as the tube was
// first defined (dot(o, o), dot(o - d, o - d), or |o x d|^2 / |d|^2 divided in doubles, then
// compared with radius^2), at radii whose square is exactly such a distance (ties) and off them.
TEST(SegmentTemplate, TubeAtTiesEqualsTheDivisionInDoubles) {
  const auto dot = [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return static_cast<std::int64_t>(a.x()) * b.x() + static_cast<std::int64_t>(a.y()) * b.y() +
           static_cast<std::int64_t>(a.z()) * b.z();
  };
  const auto divided = [&](const Eigen::Vector3i& o, const Eigen::Vector3i& d) {
    const std::int64_t od = dot(o, d), dd = dot(d, d);
    if (dd == 0 || od <= 0) return static_cast<double>(dot(o, o));
    if (od >= dd) return static_cast<double>(dot(o - d, o - d));
    const Eigen::Vector3i c(o.y() * d.z() - o.z() * d.y(), o.z() * d.x() - o.x() * d.z(),
                            o.x() * d.y() - o.y() * d.x());
    return static_cast<double>(dot(c, c)) / static_cast<double>(dd);
  };
  std::mt19937 rng(13);
  int ties = 0;
  for (int it = 0; it < 300; ++it) {
    const Eigen::Vector3i d(static_cast<int>(rng() % 31) - 15, static_cast<int>(rng() % 31) - 15,
                            static_cast<int>(rng() % 11) - 5);
    // A radius through a voxel near the line (a tie), or 0.5 (the default's 0.05 m / 0.1 m).
    const Eigen::Vector3i near(static_cast<int>(rng() % 5) - 2, static_cast<int>(rng() % 5) - 2,
                               static_cast<int>(rng() % 3) - 1);
    const double radius = it % 3 == 0 ? 0.5 : std::sqrt(divided((d / 2) + near, d));
    const SegmentTemplate t = segmentTemplate(d, radius);
    std::vector<Eigen::Vector3i> expected;
    const int r = static_cast<int>(std::ceil(radius)) + 1;
    const Eigen::Vector3i lo = d.cwiseMin(Eigen::Vector3i::Zero()).array() - r;
    const Eigen::Vector3i hi = d.cwiseMax(Eigen::Vector3i::Zero()).array() + r;
    Eigen::Vector3i o;
    for (o.z() = lo.z(); o.z() <= hi.z(); ++o.z())
      for (o.y() = lo.y(); o.y() <= hi.y(); ++o.y())
        for (o.x() = lo.x(); o.x() <= hi.x(); ++o.x()) {
          const double d2 = divided(o, d);
          ties += d2 == radius * radius ? 1 : 0;
          if (d2 <= radius * radius) expected.push_back(o);
        }
    ASSERT_EQ(t.tube, expected) << "d = " << d.transpose() << ", radius " << radius;
  }
  EXPECT_GT(ties, 100);  // the ties were met
}

// The centre line's samples (computed step to step without division) against the closed form:
// the voxel floor((steps + 2 d i) / (2 steps)) of each of the steps + 1 samples, repeats
// dropped, in every octant.
TEST(SegmentTemplate, SamplesEqualTheClosedForm) {
  std::mt19937 rng(7);
  const auto floorDiv = [](std::int64_t a, std::int64_t b) {
    return a >= 0 ? a / b : -((-a + b - 1) / b);
  };
  for (int it = 0; it < 500; ++it) {
    const int range = it % 3 == 0 ? 3 : 40;
    const Eigen::Vector3i d(static_cast<int>(rng() % (2 * range + 1)) - range,
                            static_cast<int>(rng() % (2 * range + 1)) - range,
                            static_cast<int>(rng() % (2 * range + 1)) - range);
    const int steps = std::max(1, static_cast<int>(std::ceil(d.cast<double>().norm() / 0.25)));
    std::vector<Eigen::Vector3i> expected;
    for (std::int64_t i = 0; i <= steps; ++i) {
      Eigen::Vector3i v;
      for (int a = 0; a < 3; ++a) v[a] = static_cast<int>(floorDiv(steps + 2 * d[a] * i, 2 * steps));
      if (expected.empty() || expected.back() != v) expected.push_back(v);
    }
    ASSERT_EQ(segmentSamples(d), expected) << "d = " << d.transpose();
  }
}

// The buffer overloads (the cache's: scratch reused from segment to segment, long ones then
// short ones) give what the returning ones give.
TEST(SegmentTemplate, ReusedBuffersEqualFreshResults) {
  std::mt19937 rng(5);
  std::vector<Eigen::Vector3i> samples, tube;
  TubeRows rows;
  for (int it = 0; it < 300; ++it) {
    const int range = it % 2 == 0 ? 30 : 3;
    const Eigen::Vector3i d(static_cast<int>(rng() % (2 * range + 1)) - range,
                            static_cast<int>(rng() % (2 * range + 1)) - range,
                            static_cast<int>(rng() % 9) - 4);
    const double radius = 0.5 + 0.25 * static_cast<double>(rng() % 4);
    segmentSamples(d, samples);
    segmentTube(d, radius, samples, rows, tube);
    const SegmentTemplate t = segmentTemplate(d, radius);
    ASSERT_EQ(samples, t.samples) << "d = " << d.transpose();
    ASSERT_EQ(tube, t.tube) << "d = " << d.transpose() << ", radius " << radius;
  }
}

// A segment's voxels from the cache (its tube translated to (block, linear), sorted) against
// the tube's voxels found by a scan around the segment in global coordinates and sorted; two
// a segment translated elsewhere has its voxels translated. Blocks of 8 voxels: a tube crosses
// several; of 2: many; of 3: many, by division.
class SegmentCacheTubes : public ::testing::TestWithParam<int> {};

TEST_P(SegmentCacheTubes, TranslatedTubesEqualTheSortedScan) {
  const places::GridGeometry geometry{0.1, GetParam()};
  places::Layer<places::OccupancyVoxel> layer(geometry);  // empty: nothing blocks
  BlockInterestCache blocks(VoxelInterest{});
  SegmentCache cache;
  std::mt19937 rng(11);
  const auto coordinate = [&](int range) { return static_cast<int>(rng() % (2 * range + 1)) - range; };
  const double radius_m = 0.1 + 0.01 * static_cast<double>(rng() % 5);
  const double radius_v = radius_m / geometry.voxel_size_m;
  for (int it = 0; it < 150; ++it) {
    blocks.beginUpdate(layer);
    cache.beginUpdate(true);
    const places::GlobalIndex p(coordinate(20), coordinate(20), coordinate(6));
    const Eigen::Vector3i d(coordinate(25), coordinate(25), coordinate(4));
    const places::GlobalIndex q(p.x + d.x(), p.y + d.y(), p.z + d.z());
    const SegmentKey key = segmentKey(p, q);
    const Eigen::Vector3i offset = (key.hi - key.lo).vec();
    std::vector<VoxelRef> expected;
    const int r = static_cast<int>(std::ceil(radius_v));
    const Eigen::Vector3i lo = offset.cwiseMin(Eigen::Vector3i::Zero()).array() - r;
    const Eigen::Vector3i hi = offset.cwiseMax(Eigen::Vector3i::Zero()).array() + r;
    Eigen::Vector3i o;
    for (o.z() = lo.z(); o.z() <= hi.z(); ++o.z())
      for (o.y() = lo.y(); o.y() <= hi.y(); ++o.y())
        for (o.x() = lo.x(); o.x() <= hi.x(); ++o.x())
          if (squaredDistance(o, offset) <= radius_v * radius_v) {
            const places::GlobalIndex v(key.lo.x + o.x(), key.lo.y + o.y(), key.lo.z + o.z());
            expected.emplace_back(geometry.blockOf(v),
                                  static_cast<std::uint32_t>(geometry.linear(geometry.voxelOf(v))));
          }
    std::sort(expected.begin(), expected.end());
    const auto s = cache.get(key, radius_m, geometry, blocks);
    ASSERT_FALSE(s->blocked);
    ASSERT_TRUE(s->has_tube);
    ASSERT_EQ(voxelsOf(s->tube), expected) << "lo " << key.lo.vec().transpose() << ", d "
                                    << offset.transpose();
    // The same offset elsewhere: the same voxels, translated.
    const places::GlobalIndex shift(coordinate(30), coordinate(30), coordinate(5));
    const auto t = cache.get({key.lo + shift, key.hi + shift}, radius_m, geometry, blocks);
    ASSERT_TRUE(t->has_tube);
    std::vector<VoxelRef> shifted;
    for (const auto& [eb, ei] : expected) {
      const places::GlobalIndex e = geometry.globalOf(eb, geometry.fromLinear(ei)) + shift;
      shifted.emplace_back(geometry.blockOf(e),
                           static_cast<std::uint32_t>(geometry.linear(geometry.voxelOf(e))));
    }
    std::sort(shifted.begin(), shifted.end());
    ASSERT_EQ(voxelsOf(t->tube), shifted);
    const std::size_t per_block = static_cast<std::size_t>(GetParam()) * GetParam() * GetParam();
    ASSERT_EQ(t->tube, masksOf(shifted, per_block));
    cache.endUpdate();
    blocks.endUpdate();
  }
}

// 3: a side that is no power of two (divisions, not shifts, find the blocks).
INSTANTIATE_TEST_SUITE_P(BlockSides, SegmentCacheTubes, ::testing::Values(8, 2, 3));

// The cache's index through growth and sweeps: thousands of keys, each asked for again in
// the next update finds the same segment; one asked for every update stays; those not asked
// for are forgotten within 2 kKeepUpdates updates, and asked for again are built anew with the
// same voxels.
TEST(SegmentCacheIndex, FindsKeptEntriesAndForgetsUnusedOnes) {
  const places::GridGeometry geometry{0.1, 8};
  places::Layer<places::OccupancyVoxel> layer(geometry);
  BlockInterestCache blocks(VoxelInterest{});
  SegmentCache cache;
  const auto keyOf = [](int i) {
    return segmentKey(places::GlobalIndex(i % 50, i / 50, 0), places::GlobalIndex(i % 50 + 3, i / 50 + 1, 1));
  };
  const auto update = [&](const auto& ask) {
    blocks.beginUpdate(layer);
    cache.beginUpdate(true);
    ask();
    cache.endUpdate();
    blocks.endUpdate();
  };
  std::vector<std::shared_ptr<SharedSegment>> first;
  update([&] {
    for (int i = 0; i < 3000; ++i) first.push_back(cache.get(keyOf(i), 0.05, geometry, blocks));
  });
  EXPECT_EQ(cache.size(), 3000u);
  update([&] {  // the same segments (by address), one per key
    for (int i = 0; i < 3000; ++i) ASSERT_EQ(cache.get(keyOf(i), 0.05, geometry, blocks), first[i]);
  });
  ASSERT_TRUE(first[7]->has_tube);
  const BlockMasks voxels = first[7]->tube;
  const std::weak_ptr<SharedSegment> forgotten = first[7];
  const std::shared_ptr<SharedSegment> held = first[9];  // as a region holds its segments
  first.clear();
  std::shared_ptr<SharedSegment> kept;
  for (std::uint64_t u = 0; u < 2 * SegmentCache::kKeepUpdates; ++u)
    update([&] { kept = cache.get(keyOf(5), 0.05, geometry, blocks); });
  EXPECT_EQ(cache.size(), 2u);  // every other entry forgotten; the held one unused but kept
  std::shared_ptr<SharedSegment> again;
  update([&] {
    EXPECT_EQ(cache.get(keyOf(9), 0.05, geometry, blocks), held);
    EXPECT_EQ(cache.get(keyOf(5), 0.05, geometry, blocks), kept);
    again = cache.get(keyOf(7), 0.05, geometry, blocks);
  });
  ASSERT_TRUE(again->has_tube);
  EXPECT_TRUE(forgotten.expired());  // built anew
  EXPECT_EQ(again->tube, voxels);
  EXPECT_EQ(again->key, keyOf(7));
}

// A sphere's voxels with their range of squared radii against the plain overload, and that
// range against the scanned box's largest inside and smallest outside squared distance;
// centres on voxel centres and faces, radii on a voxel centre's distance (ties) and off them.
TEST(SphereVoxels, RadiusRangeEqualsAScanOfTheBox) {
  const places::GridGeometry g{0.1, 8};
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int it = 0; it < 600; ++it) {
    Eigen::Vector3d centre(unit(rng), unit(rng), unit(rng));
    if (it % 3 == 0) centre = g.centerOf(g.globalIndexOf(centre));           // a voxel centre
    if (it % 3 == 1) centre.x() = std::round(centre.x() / 0.1) * 0.1;        // a voxel face
    double radius = 0.02 + 0.6 * (0.5 + 0.5 * unit(rng));
    if (it % 4 == 0) {  // exactly a voxel centre's distance
      const places::GlobalIndex v = g.globalIndexOf(centre + Eigen::Vector3d(radius, 0.05, 0.0));
      radius = std::sqrt((g.centerOf(v) - centre).squaredNorm());
    }
    const Sphere sphere{centre, radius};
    double lo2 = 0.0, hi2 = 0.0;
    const std::vector<VoxelRef> voxels = primitiveVoxels(sphere, g, &lo2, &hi2);
    ASSERT_EQ(voxels, primitiveVoxels(sphere, g)) << "centre " << centre.transpose() << " r " << radius;
    // The box addVoxelsSorted scans, every voxel's squared distance.
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(radius);
    const Eigen::Vector3i lo = ((centre - r) / 0.1).array().floor().cast<int>() - 1;
    const Eigen::Vector3i hi = ((centre + r) / 0.1).array().floor().cast<int>() + 1;
    const double outside = radius + 0.49 * g.voxel_size_m;
    double in_max = -std::numeric_limits<double>::infinity(), out_min = outside * outside;
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const double d2 = (g.centerOf(places::GlobalIndex(x, y, z)) - centre).squaredNorm();
          if (d2 <= radius * radius)
            in_max = std::max(in_max, d2);
          else
            out_min = std::min(out_min, d2);
        }
    ASSERT_EQ(lo2, in_max);
    ASSERT_EQ(hi2, out_min);
  }
}

// A random voxel list over a few blocks, sorted by block then index, each voxel once; the
// blocks' x is -1, 0 or 1 times `spread`.
std::vector<VoxelRef> randomVoxels(std::mt19937& rng, std::size_t voxels_per_block, int spread = 1) {
  std::set<VoxelRef> voxels;
  const int n = 1 + static_cast<int>(rng() % 40);
  for (int k = 0; k < n; ++k)
    voxels.emplace(places::BlockIndex(static_cast<int>(rng() % 3) * spread - spread,
                                      static_cast<int>(rng() % 2), static_cast<int>(rng() % 2)),
                   static_cast<std::uint32_t>(rng() % voxels_per_block));
  return {voxels.begin(), voxels.end()};
}

// Three block sizes: masks of one word (8 voxels), of several, and the default 8^3.
class BlockMasksOf : public ::testing::TestWithParam<std::size_t> {};

// Masks from sorted voxels and from the builder (voxels in any order, repeated) give back the
// voxels; each mask's popcount is its block's voxel count.
TEST_P(BlockMasksOf, RoundTripTheVoxels) {
  const std::size_t kPerBlock = GetParam();
  std::mt19937 rng(9);
  MaskBuilder builder;
  for (int it = 0; it < 200; ++it) {
    const std::vector<VoxelRef> voxels = randomVoxels(rng, kPerBlock);
    const BlockMasks m = masksOf(voxels, kPerBlock);
    ASSERT_EQ(m.words, maskWords(kPerBlock));
    ASSERT_EQ(voxelsOf(m), voxels);
    ASSERT_EQ(m.voxels(), voxels.size());
    std::map<places::BlockIndex, std::size_t> per_block;
    for (const auto& v : voxels) ++per_block[v.first];
    ASSERT_EQ(m.blocks.size(), per_block.size());
    for (std::size_t k = 0; k < m.blocks.size(); ++k)
      ASSERT_EQ(popcount(m.mask(k)), per_block.at(m.blocks[k]));
    std::vector<VoxelRef> shuffled = voxels;
    shuffled.insert(shuffled.end(), voxels.begin(), voxels.begin() + static_cast<std::ptrdiff_t>(voxels.size() / 2));
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    builder.begin(kPerBlock);
    for (const auto& [b, i] : shuffled) builder.add(b, i);
    ASSERT_EQ(builder.finish(), m);
  }
}

INSTANTIATE_TEST_SUITE_P(BlockSizes, BlockMasksOf, ::testing::Values(8, 64, 512));

// Two block sizes: parts of few and of many voxels.
class RegionVoxelsUnion : public ::testing::TestWithParam<std::size_t> {};

TEST_P(RegionVoxelsUnion, OredUnionEqualsThePlainUnion) {
  const std::size_t kPerBlock = GetParam();
  std::mt19937 rng(5);
  std::vector<MaskList> pool;
  for (int k = 0; k < 12; ++k) {
    const int spread = k % 4 == 3 ? (1 << 22) : 1;  // a few lists with far blocks too
    pool.push_back(std::make_shared<const BlockMasks>(
        masksOf(randomVoxels(rng, kPerBlock, spread), kPerBlock)));
  }
  RegionVoxels region;
  std::vector<MaskList> current;
  std::map<places::BlockIndex, std::set<std::uint32_t>> previous;
  for (int round = 0; round < 300; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    // Add, drop or replace a few lists (sometimes the same list twice, sometimes nothing).
    const int op = static_cast<int>(rng() % 4);
    if (op == 0 || current.empty()) current.push_back(pool[rng() % pool.size()]);
    if (op == 1 && !current.empty()) current.erase(current.begin() + rng() % current.size());
    if (op == 2) current[rng() % current.size()] = pool[rng() % pool.size()];
    if (round % 50 == 49) current.clear();
    if (round % 23 == 22)  // most lists replaced at once: every block re-ORed
      for (MaskList& l : current) l = pool[rng() % pool.size()];
    std::vector<MaskList> given = current;
    if (round % 7 == 0) given.push_back(nullptr);  // skipped
    std::shuffle(given.begin(), given.end(), rng);
    std::map<places::BlockIndex, std::set<std::uint32_t>> expected;
    for (const MaskList& l : current)
      for (const auto& [b, i] : voxelsOf(*l)) expected[b].insert(i);
    const bool changed = region.assign(given, maskWords(kPerBlock));
    EXPECT_EQ(changed, expected != previous);  // whether a voxel entered or left
    ASSERT_EQ(region.parts().size(), expected.size());
    auto e = expected.begin();
    for (std::size_t k = 0; k < region.parts().size(); ++k, ++e) {
      const RegionVoxels::Part& part = region.parts()[k];
      ASSERT_EQ(part.block, e->first);
      ASSERT_EQ(part.voxels, e->second.size());
      std::vector<VoxelRef> want;
      for (const std::uint32_t i : e->second) want.emplace_back(e->first, i);
      ASSERT_EQ(region.mask(k).size(), maskWords(kPerBlock));
      const BlockMasks m = masksOf(want, kPerBlock);
      ASSERT_EQ(std::vector<std::uint64_t>(m.bits.begin(), m.bits.end()),
                std::vector<std::uint64_t>(region.mask(k).begin(), region.mask(k).end()));
    }
    previous = std::move(expected);
  }
}

INSTANTIATE_TEST_SUITE_P(BlockSizes, RegionVoxelsUnion, ::testing::Values(64, 512));

// A block part's sum from masks (popcount x log 2 plus the uncertain voxels' entropies)
// against a voxel-by-voxel sum over the part's voxels of their entropy and interest, on a
// random block (unobserved, free, uncertain and occupied voxels; frontier_only off and on,
// the block's face neighbours unallocated or observed free).
TEST(RegionVoxelsSum, PartSumEqualsAVoxelByVoxelSum) {
  const places::GridGeometry g{0.1, 8};
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int it = 0; it < 40; ++it) {
    places::Layer<places::OccupancyVoxel> layer(g);
    const places::BlockIndex b(0, 0, 0);
    auto& block = layer.allocateBlock(b);
    for (std::size_t i = 0; i < block.voxels().size(); ++i) {
      const double r = u(rng);
      if (r < 0.3) continue;  // unobserved
      places::OccupancyVoxel& v = block.voxel(i);
      v.observed = true;
      v.log_odds = static_cast<float>(r < 0.5 ? -2.0 : (r < 0.8 ? 4 * u(rng) - 2 : 3.5));
    }
    if (it % 2 == 1)  // a free face neighbour: its face's unobserved voxels become frontier
      for (auto& v : layer.allocateBlock(places::BlockIndex(-1, 0, 0)).voxels()) {
        v.observed = true;
        v.log_odds = -2.0f;
      }
    const VoxelInterest interest{0.35, 0.65, it % 4 >= 2};
    BlockInterestCache blocks(interest);
    blocks.beginUpdate(layer);
    const BlockInterestCache::Entry& e = blocks.entry(b);
    std::vector<VoxelRef> part;
    for (std::uint32_t i = 0; i < 512; ++i)
      if (rng() % 3 != 0) part.emplace_back(b, i);
    // The reference: each voxel's entropy; unobserved ones count when of interest at all
    // (frontier_only: next to an observed free voxel inside the block or across x = 0).
    double entropy = 0.0;
    std::size_t num = 0;
    for (const auto& [pb, i] : part) {
      const places::OccupancyVoxel& v = block.voxel(i);
      bool of_interest = false;
      const double h = interest.entropy(&v, of_interest);
      if (!v.observed && interest.frontier_only) {
        const places::VoxelIndex x = g.fromLinear(i);
        of_interest = false;
        for (int f = 0; f < 6; ++f) {
          places::VoxelIndex q = x;
          (f < 2 ? q.x : f < 4 ? q.y : q.z) += f % 2 == 0 ? 1 : -1;
          const int c = f < 2 ? q.x : f < 4 ? q.y : q.z;
          if (c >= 8 || (c < 0 && f != 1)) continue;
          if (c < 0) {
            of_interest = of_interest || it % 2 == 1;
            continue;
          }
          const places::OccupancyVoxel& n = block.voxel(g.linear(q));
          of_interest = of_interest || (n.observed && occupancyProbability(n) <= interest.free_max);
        }
      }
      if (!of_interest) continue;
      entropy += h;
      ++num;
    }
    const PartSum s = sumPart(masksOf(part, 512).mask(0), e, interest);
    EXPECT_EQ(s.num_voxels, num) << "it " << it;
    EXPECT_NEAR(s.entropy, entropy, 1e-9) << "it " << it;
    blocks.endUpdate();
  }
}

// Random churn of places (moves by a voxel or more, radius changes, new ids, removals, some
// moves of less than a voxel): after every step the cached inputs equal placeRegions' built
// afresh, field for field, and unchanged places far from any change are kept.
TEST(PlaceRegionCache, EqualsInputsBuiltAfreshThroughRandomChurn) {
  namespace layout = dsg::layout;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  UtilityConfig config;
  config.edge_max_length_m = 1.5;
  places::GridGeometry geometry;
  geometry.voxel_size_m = 0.1;
  geometry.voxels_per_side = 8;
  dsg::SceneGraph graph;
  std::uint64_t next_id = 0;
  const auto add = [&](const Eigen::Vector3d& p, double r) {
    dsg::PlaceNodeAttributes a;
    a.position = p;
    a.distance = r;
    graph.addNode(layout::kPlaceLayer, dsg::NodeSymbol(layout::kPlacePrefix, next_id++), std::move(a));
  };
  for (int k = 0; k < 300; ++k) add({12.0 * u(rng), 8.0 * u(rng), 0.3 + 1.5 * u(rng)}, 0.2 + 0.5 * u(rng));
  PlaceRegionCache cache;
  std::vector<RegionInput> cached;
  std::size_t kept_total = 0;
  for (int step = 0; step < 40; ++step) {
    const std::vector<dsg::NodeId> ids = placeIds(graph);
    cache.update(graph, ids, config, geometry, cached);
    const std::vector<RegionInput> fresh = placeRegions(graph, ids, config, geometry);
    ASSERT_EQ(cached.size(), fresh.size()) << step;
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      ASSERT_EQ(cached[k].id, fresh[k].id) << step;
      ASSERT_EQ(cached[k].key, fresh[k].key) << step << " " << k;
      ASSERT_EQ(cached[k].partners, fresh[k].partners) << step << " " << k;
      ASSERT_EQ(cached[k].segments, fresh[k].segments) << step << " " << k;
      ASSERT_EQ(cached[k].region.spheres.size(), fresh[k].region.spheres.size());
    }
    if (step > 0) kept_total += cache.kept();
    // Churn: a few places in one corner of the map change each step.
    for (int c = 0; c < 6; ++c) {
      const std::vector<dsg::NodeId> now = placeIds(graph);
      const dsg::NodeId id = now[static_cast<std::size_t>(u(rng) * static_cast<double>(now.size()))];
      auto& a = *graph.getNode(id).as<dsg::PlaceNodeAttributes>();
      if (a.position.x() > 4.0) continue;  // the rest of the map stays as it is
      const double what = u(rng);
      if (what < 0.25) {
        a.position += Eigen::Vector3d(0.3 * u(rng) - 0.15, 0.3 * u(rng) - 0.15, 0.0);
      } else if (what < 0.4) {
        a.position.x() += 0.01;  // within its voxel, most of the time
      } else if (what < 0.55) {
        a.distance += 0.05;
      } else if (what < 0.75) {
        const Eigen::Vector3d p = a.position;
        const double r = a.distance;
        graph.removeNode(id);
        add(p, r);  // the same place under a new id
      } else if (what < 0.9) {
        graph.removeNode(id);
      } else {
        add({4.0 * u(rng), 8.0 * u(rng), 0.3 + 1.5 * u(rng)}, 0.3);
      }
    }
  }
  // Two thirds of the map never change: most inputs are kept.
  EXPECT_GT(kept_total, 39u * 150u);
}

}  // namespace
}  // namespace dsgx::planner::detail
