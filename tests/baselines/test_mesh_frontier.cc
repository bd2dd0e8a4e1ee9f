// Mesh frontiers: boundary edges of a welded mesh. A 6 x 6 grid of unit squares with the central
// 2 x 2 removed (a square with a hole), given as separate squares with duplicated (and slightly
// jittered) corners: after welding, the boundary vertices are exactly the 24 of the outer border
// and the 8 of the hole's; without welding every vertex would be. A closed cube has none.
#include <gtest/gtest.h>

#include <set>

#include "dsgx/baselines/mesh_frontier.h"
#include "dsgx/baselines/mesh_frontier_planner.h"

namespace dsgx::baselines {
namespace {

// Squares of the grid as independent quads (4 own vertices, 2 triangles each).
IndexedMesh squareWithHole(double jitter) {
  IndexedMesh m;
  int n = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      if (i >= 2 && i < 4 && j >= 2 && j < 4) continue;  // the hole
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (const auto& [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
        const double e = jitter * ((n++ % 3) - 1);
        m.vertices.emplace_back(i + di + e, j + dj - e, 0.0);
      }
      m.triangles.push_back({base, base + 1, base + 2});
      m.triangles.push_back({base, base + 2, base + 3});
    }
  return m;
}

bool onOuterBorder(const Eigen::Vector3d& p) {
  return std::abs(p.x()) < 1e-3 || std::abs(p.x() - 6) < 1e-3 || std::abs(p.y()) < 1e-3 ||
         std::abs(p.y() - 6) < 1e-3;
}
bool onHoleBorder(const Eigen::Vector3d& p) {
  const bool in = p.x() > 1.999 && p.x() < 4.001 && p.y() > 1.999 && p.y() < 4.001;
  const bool inner = p.x() > 2.001 && p.x() < 3.999 && p.y() > 2.001 && p.y() < 3.999;
  return in && !inner;
}

TEST(MeshFrontier, BoundaryEdgesOfASquareWithAHole) {
  const IndexedMesh raw = squareWithHole(1e-6);
  EXPECT_EQ(boundaryVertices(raw).size(), raw.vertices.size());  // unwelded: every edge is open
  const IndexedMesh welded = weldVertices(raw, 1e-4);
  EXPECT_EQ(welded.vertices.size(), 49u - 1u);  // 7 x 7 grid points but the hole's centre
  EXPECT_EQ(welded.triangles.size(), raw.triangles.size());
  const auto boundary = boundaryVertices(welded);
  EXPECT_EQ(boundary.size(), 24u + 8u);
  std::size_t outer = 0, hole = 0;
  for (const auto i : boundary) {
    const Eigen::Vector3d& p = welded.vertices[i];
    EXPECT_TRUE(onOuterBorder(p) || onHoleBorder(p)) << p.transpose();
    outer += onOuterBorder(p) ? 1 : 0;
    hole += onHoleBorder(p) ? 1 : 0;
  }
  EXPECT_EQ(outer, 24u);
  EXPECT_EQ(hole, 8u);
}

TEST(MeshFrontier, ClosedCubeHasNoBoundary) {
  IndexedMesh m;
  // Six faces, each with its own four corners (unwelded), wound consistently.
  const int faces[6][4][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}},
                              {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
                              {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}},
                              {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
                              {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}},
                              {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}};
  for (const auto& f : faces) {
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    for (const auto& c : f) m.vertices.emplace_back(c[0], c[1], c[2]);
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  EXPECT_EQ(boundaryVertices(m).size(), 24u);
  const IndexedMesh welded = weldVertices(m, 1e-4);
  EXPECT_EQ(welded.vertices.size(), 8u);
  EXPECT_TRUE(boundaryVertices(welded).empty());
}

TEST(MeshFrontier, WeldingDropsCollapsedTriangles) {
  IndexedMesh m;
  m.vertices = {{0, 0, 0}, {1e-6, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 2}};
  const IndexedMesh w = weldVertices(m, 1e-4);
  EXPECT_EQ(w.vertices.size(), 3u);
  ASSERT_EQ(w.triangles.size(), 1u);
}

TEST(MeshFrontier, EuclideanClustersJoinWithinTheTolerance) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(0.1 * i, 0, 0);        // a chain, 0.1 apart
  for (int i = 0; i < 5; ++i) pts.emplace_back(5 + 0.1 * i, 0, 0);     // a short one, far away
  for (int i = 0; i < 12; ++i) pts.emplace_back(0.1 * i, 3, 0.05 * i);  // another
  const auto clusters = euclideanClusters(pts, 0.15, 6);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].size(), 20u);
  EXPECT_EQ(clusters[1].size(), 12u);
  EXPECT_EQ(clusters[1].front(), 25u);
  EXPECT_EQ(euclideanClusters(pts, 0.05, 1).size(), pts.size());  // nothing within 0.05
}

TEST(MeshFrontier, ClustersOfTheHoleInTheHeightBand) {
  // The square with a hole stood up as a wall (y = 0 plane, z up): points in the band only.
  IndexedMesh m = squareWithHole(0.0);
  for (auto& v : m.vertices) v = Eigen::Vector3d(v.x() * 0.2, 0.0, v.y() * 0.2);  // 1.2 m square
  MeshFrontierConfig c;
  c.min_height_m = 0.3;   // drops the bottom border (z = 0) and the row at z = 0.2
  c.max_height_m = 1.05;  // drops the top border (z = 1.2)
  c.cluster_tolerance_m = 0.25;
  c.min_cluster_points = 2;
  const auto clusters = meshFrontierClusters(m, c, 0.0);
  std::size_t points = 0;
  for (const auto& cl : clusters)
    for (const auto& p : cl.points) {
      EXPECT_GE(p.z(), 0.3);
      EXPECT_LE(p.z(), 1.0);
      ++points;
    }
  // Left and right borders at z = 0.4, 0.6, 0.8, 1.0 (8) and the hole's 8 points.
  EXPECT_EQ(points, 16u);
}

}  // namespace
}  // namespace dsgx::baselines
