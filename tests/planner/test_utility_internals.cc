// The utility's private building blocks (planner/src/utility_segments.h,
// utility_region_voxels.h) against brute force: a segment's tube template against a scan of
// its whole bounding box, and a region's incrementally counted voxels against the plain union
// of its lists, through random sequences of lists coming and going.
#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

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

// A random voxel list over a few blocks, sorted by block then index, each voxel once.
VoxelList randomList(std::mt19937& rng, std::size_t voxels_per_block) {
  std::set<VoxelRef> voxels;
  const int n = 1 + static_cast<int>(rng() % 40);
  for (int k = 0; k < n; ++k)
    voxels.emplace(places::BlockIndex(static_cast<int>(rng() % 3), static_cast<int>(rng() % 2), 0),
                   static_cast<std::uint32_t>(rng() % voxels_per_block));
  return std::make_shared<const std::vector<VoxelRef>>(voxels.begin(), voxels.end());
}

TEST(RegionVoxels, CountedUnionEqualsThePlainUnion) {
  constexpr std::size_t kPerBlock = 64;
  std::mt19937 rng(5);
  std::vector<VoxelList> pool;
  for (int k = 0; k < 12; ++k) pool.push_back(randomList(rng, kPerBlock));
  RegionVoxels region;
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
    const bool changed = region.assign(given, kPerBlock);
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

}  // namespace
}  // namespace dsgx::planner::detail
