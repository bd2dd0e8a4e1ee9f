// splitRow on hand-made voxel sets: which clusters are cut, into how many pieces, and where.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "dsgx/objects/row_split.h"

namespace dsgx::objects {
namespace {

using places::GlobalIndex;
using Voxels = std::vector<GlobalIndex>;

// A slab along x: columns [x0, x1), y in [0, depth), z in [0, height).
void addSlab(Voxels& out, int x0, int x1, int depth, int height) {
  for (int x = x0; x < x1; ++x)
    for (int y = 0; y < depth; ++y)
      for (int z = 0; z < height; ++z) out.push_back({x, y, z});
}

Voxels sorted(Voxels v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::pair<int, int> xRange(const Voxels& piece) {
  int lo = piece.front().x, hi = piece.front().x;
  for (const auto& v : piece) lo = std::min(lo, v.x), hi = std::max(hi, v.x);
  return {lo, hi};
}

const places::GridGeometry kGrid{};  // 0.10 m voxels

TEST(RowSplit, ShortOrPriorlessClustersAreNotCut) {
  Voxels row;
  addSlab(row, 0, 14, 4, 8);  // 1.4 m < 2.5 * 0.6 m
  row = sorted(row);
  EXPECT_EQ(splitRow(row, kGrid, {0.6, 2.5, 8}).size(), 1u);
  Voxels sofa;
  addSlab(sofa, 0, 24, 8, 8);
  sofa = sorted(sofa);
  EXPECT_EQ(splitRow(sofa, kGrid, {0.0, 2.5, 8}).size(), 1u);  // no width prior
  EXPECT_EQ(splitRow(sofa, kGrid, {0.6, 2.5, 8}).size(), 4u);  // 2.4 m of 0.6 m modules
}

TEST(RowSplit, PiecesPartitionTheClusterAndCutsSnapToConcavities) {
  // Three 0.6 m modules whose seams are concave: the columns x = 5 and x = 12 hold one voxel
  // (a recess), the rest 4 x 8. Nominal cuts (equal thirds of 18 columns) fall after x = 5
  // and x = 11; the cut moves to the thinnest column within 0.15 m: x = 5 and x = 12.
  Voxels row;
  addSlab(row, 0, 5, 4, 8);
  row.push_back({5, 0, 0});
  addSlab(row, 6, 12, 4, 8);
  row.push_back({12, 0, 0});
  addSlab(row, 13, 18, 4, 8);
  row = sorted(row);
  const auto pieces = splitRow(row, kGrid, {0.6, 2.5, 8});
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_EQ(xRange(pieces[0]), std::make_pair(0, 5));
  EXPECT_EQ(xRange(pieces[1]), std::make_pair(6, 12));
  EXPECT_EQ(xRange(pieces[2]), std::make_pair(13, 17));
  // A partition: every voxel in exactly one piece, each piece sorted.
  std::set<GlobalIndex> all;
  std::size_t total = 0;
  for (const auto& p : pieces) {
    EXPECT_TRUE(std::is_sorted(p.begin(), p.end()));
    all.insert(p.begin(), p.end());
    total += p.size();
  }
  EXPECT_EQ(total, row.size());
  EXPECT_EQ(all.size(), row.size());
}

TEST(RowSplit, SmallPiecesJoinTheirNeighbour) {
  // 1.6 m long: three pieces by width, but the last third is a thin strip of 6 voxels.
  Voxels row;
  addSlab(row, 0, 11, 4, 8);
  addSlab(row, 11, 17, 1, 1);
  row = sorted(row);
  const auto pieces = splitRow(row, kGrid, {0.5, 2.5, 8});
  for (const auto& p : pieces) EXPECT_GE(p.size(), 8u);
  std::size_t total = 0;
  for (const auto& p : pieces) total += p.size();
  EXPECT_EQ(total, row.size());
}

TEST(RowSplit, SlicesOfARingGiveOnePiecePerSide) {
  // Two rows of 18 columns (y 0..3 and y 8..11), joined at the x = 0 end (a U round a table):
  // each piece lies on one side.
  Voxels ring;
  for (int x = 0; x < 18; ++x)
    for (const int y0 : {0, 8})
      for (int y = y0; y < y0 + 4; ++y)
        for (int z = 0; z < 4; ++z) ring.push_back({x, y, z});
  for (int y = 4; y < 8; ++y)
    for (int z = 0; z < 4; ++z) ring.push_back({0, y, z});
  ring = sorted(ring);
  const auto pieces = splitRow(ring, kGrid, {0.6, 2.5, 8, 0.18});
  ASSERT_GE(pieces.size(), 5u);  // 3 slices, the two far ones in two parts each
  std::size_t total = 0;
  for (const auto& p : pieces) {
    total += p.size();
    int y_lo = p.front().y, y_hi = p.front().y;
    for (const auto& v : p) y_lo = std::min(y_lo, v.y), y_hi = std::max(y_hi, v.y);
    if (xRange(p).first > 0) {
      EXPECT_TRUE(y_hi <= 3 || y_lo >= 8) << y_lo << ".." << y_hi;
    }
  }
  EXPECT_EQ(total, ring.size());
}

TEST(RowSplit, RotatedRowsAreCutAlongTheirLongAxis) {
  // A row along y (x <-> y swapped): the cut is across y.
  Voxels row;
  for (int y = 0; y < 18; ++y)
    for (int x = 0; x < 4; ++x)
      for (int z = 0; z < 8; ++z) row.push_back({x, y, z});
  row = sorted(row);
  const auto pieces = splitRow(row, kGrid, {0.6, 2.5, 8});
  ASSERT_EQ(pieces.size(), 3u);
  for (const auto& p : pieces) EXPECT_EQ(p.size(), 6u * 4 * 8);
}

}  // namespace
}  // namespace dsgx::objects
