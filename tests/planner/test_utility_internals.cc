// The utility's private building blocks (planner/src/utility_segments.h, utility_regions.h,
// utility_region_voxels.h) against brute force: a segment's tube template against a scan of
// its whole bounding box, the cache's translated tubes against a scan in global coordinates
// (across block boundaries, wherever the segment lies), a sphere's range of squared radii with
// the same voxels against a scan of its box, and a region's incrementally counted voxels
// against the plain union of its lists, through random sequences of lists coming and going
// (count arrays recycled through a pool shared with another region); the centre line's
// samples against their closed form.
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

#include "dsgx/places/layer.h"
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
  std::vector<std::pair<int, int>> rows;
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
// several; of 2: many.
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
    ASSERT_TRUE(s->voxels);
    ASSERT_EQ(*s->voxels, expected) << "lo " << key.lo.vec().transpose() << ", d "
                                    << offset.transpose();
    // The same offset elsewhere: the same voxels, translated.
    const places::GlobalIndex shift(coordinate(30), coordinate(30), coordinate(5));
    const auto t = cache.get({key.lo + shift, key.hi + shift}, radius_m, geometry, blocks);
    ASSERT_TRUE(t->voxels);
    std::vector<VoxelRef> shifted;
    for (const auto& [eb, ei] : expected) {
      const places::GlobalIndex e = geometry.globalOf(eb, geometry.fromLinear(ei)) + shift;
      shifted.emplace_back(geometry.blockOf(e),
                           static_cast<std::uint32_t>(geometry.linear(geometry.voxelOf(e))));
    }
    std::sort(shifted.begin(), shifted.end());
    ASSERT_EQ(*t->voxels, shifted);
    cache.endUpdate();
    blocks.endUpdate();
  }
}

INSTANTIATE_TEST_SUITE_P(BlockSides, SegmentCacheTubes, ::testing::Values(8, 2));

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

// A random voxel list over a few blocks, sorted by block then index, each voxel once.
VoxelList randomList(std::mt19937& rng, std::size_t voxels_per_block) {
  std::set<VoxelRef> voxels;
  const int n = 1 + static_cast<int>(rng() % 40);
  for (int k = 0; k < n; ++k)
    voxels.emplace(places::BlockIndex(static_cast<int>(rng() % 3), static_cast<int>(rng() % 2), 0),
                   static_cast<std::uint32_t>(rng() % voxels_per_block));
  return std::make_shared<const std::vector<VoxelRef>>(voxels.begin(), voxels.end());
}

// Two block sizes: parts of few and of many voxels.
class RegionVoxelsUnion : public ::testing::TestWithParam<std::size_t> {};

TEST_P(RegionVoxelsUnion, CountedUnionEqualsThePlainUnion) {
  const std::size_t kPerBlock = GetParam();
  std::mt19937 rng(5);
  std::vector<VoxelList> pool;
  for (int k = 0; k < 12; ++k) pool.push_back(randomList(rng, kPerBlock));
  RegionVoxels region;
  // A second region shares the count pool: it takes arrays the first gives back, and the
  // first takes its (each must come back zeroed for the unions to hold).
  RegionVoxels other;
  CountPool counts;
  std::vector<VoxelList> current;
  std::map<places::BlockIndex, std::set<std::uint32_t>> previous;
  for (int round = 0; round < 200; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    // Add, drop or replace a few lists (sometimes the same list twice, sometimes nothing).
    const int op = static_cast<int>(rng() % 4);
    if (op == 0 || current.empty()) current.push_back(pool[rng() % pool.size()]);
    if (op == 1 && !current.empty()) current.erase(current.begin() + rng() % current.size());
    if (op == 2) current[rng() % current.size()] = pool[rng() % pool.size()];
    if (round % 50 == 49) current.clear();
    std::vector<VoxelList> given = current;
    if (round % 7 == 0) given.push_back(nullptr);  // skipped
    std::shuffle(given.begin(), given.end(), rng);
    std::map<places::BlockIndex, std::set<std::uint32_t>> expected;
    for (const VoxelList& l : current)
      for (const auto& [b, i] : *l) expected[b].insert(i);
    const bool changed = region.assign(given, kPerBlock, &counts);
    if (round % 3 == 0) {  // the other region churns through arrays: taking and giving back
      other.assign({pool[rng() % pool.size()], pool[rng() % pool.size()]}, kPerBlock, &counts);
      if (round % 2 == 0)
        other.assign({}, kPerBlock, &counts);
      else
        other.release(counts);  // as a region that leaves
      ASSERT_TRUE(other.parts().empty());
    }
    EXPECT_EQ(changed, expected != previous);  // whether a voxel entered or left
    ASSERT_EQ(region.parts().size(), expected.size());
    auto e = expected.begin();
    for (const RegionVoxels::Part& part : region.parts()) {
      ASSERT_EQ(part.block, e->first);
      ASSERT_EQ(part.linear, std::vector<std::uint32_t>(e->second.begin(), e->second.end()));
      ++e;
    }
    previous = std::move(expected);
  }
}

INSTANTIATE_TEST_SUITE_P(BlockSizes, RegionVoxelsUnion, ::testing::Values(64, 512));

}  // namespace
}  // namespace dsgx::planner::detail
