// Observed floor by rasterising mesh triangles onto GT room polygons; PLY reading.
#include <gtest/gtest.h>

#include <cstring>

#include "dsgx/core/error.h"
#include "dsgx/eval/observed_floor.h"
#include "dsgx/eval/ply_reader.h"
#include "dsgx/mesh/labels.h"
#include "eval_fixtures.h"

namespace dsgx::eval {
namespace {

// Two triangles covering [x0, x1] x [y0, y1] at height z, of class `cls`.
void addQuad(ObservedMesh& m, double x0, double y0, double x1, double y1, double z, std::uint16_t cls) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}});
  m.classes.insert(m.classes.end(), 4, cls);
  m.faces.push_back({base, base + 1, base + 2});
  m.faces.push_back({base, base + 2, base + 3});
}

mesh::GroundTruth oneRoom() {
  mesh::GroundTruth gt;
  gt.rooms.push_back(testing::boxRoom(1, "kitchen", 0, 0, 4, 2));
  gt.rooms.push_back(testing::boxRoom(2, "garden", 4, 0, 8, 2, /*counted=*/false));
  return gt;
}

TEST(ObservedFloor, HalfTheFloorSeen) {
  const std::uint16_t floor = mesh::classFromName("floor").value;
  const std::uint16_t bed = mesh::classFromName("bed").value;
  ObservedMesh m;
  addQuad(m, 0, 0, 2, 2, 0.0, floor);   // left half of the floor
  addQuad(m, 2, 0, 4, 2, 2.5, floor);   // the ceiling over the right half: too high
  addQuad(m, 0, 0, 4, 2, -1.0, floor);  // a floor below: too low
  const EvalConfig cfg;
  const ObservedFloor f = observeFloor(m, oneRoom(), cfg);
  ASSERT_EQ(f.fraction_by_room.size(), 1u);  // uncounted rooms are not evaluated
  EXPECT_DOUBLE_EQ(f.fraction(1), 0.5);
  EXPECT_DOUBLE_EQ(f.fraction(2), 0.0);

  // A bed top over the right half observes it for "any", not for "floor".
  addQuad(m, 2, 0, 4, 2, 0.5, bed);
  EXPECT_DOUBLE_EQ(observeFloor(m, oneRoom(), cfg).fraction(1), 1.0);
  EvalConfig floor_only;
  floor_only.observed_classes = "floor";
  EXPECT_DOUBLE_EQ(observeFloor(m, oneRoom(), floor_only).fraction(1), 0.5);
}

TEST(ObservedFloor, VerticalTrianglesObserveNothing) {
  ObservedMesh m;
  m.vertices = {{1, 0, 0}, {1, 2, 0}, {1, 2, 0.8}};
  m.faces = {{0, 1, 2}};
  EXPECT_DOUBLE_EQ(observeFloor(m, oneRoom(), EvalConfig{}).fraction(1), 0.0);
  EXPECT_DOUBLE_EQ(observeFloor(ObservedMesh{}, oneRoom(), EvalConfig{}).fraction(1), 0.0);
}

TEST(ObservedFloor, BadInput) {
  ObservedMesh m;
  m.vertices = {{0, 0, 0}};
  m.faces = {{0, 0, 3}};
  EXPECT_THROW(observeFloor(m, oneRoom(), EvalConfig{}), InputError);
  EvalConfig bad;
  bad.floor_cell_m = 0.0;
  EXPECT_THROW(observeFloor(ObservedMesh{}, oneRoom(), bad), InputError);
  ObservedMesh unlabelled;
  unlabelled.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  unlabelled.faces = {{0, 1, 2}};
  EvalConfig floor_only;
  floor_only.observed_classes = "floor";
  EXPECT_THROW(observeFloor(unlabelled, oneRoom(), floor_only), InputError);
}

TEST(ObservedFloor, FromDsgMesh) {
  dsg::SceneGraph g;
  EXPECT_FALSE(observedMeshFromDsg(g).has_value());
  dsg::DsgMesh dm;
  dm.points = {{0, 0, 0}, {4, 0, 0}, {4, 2, 0}};
  dm.labels = {1, 1, 99999};
  dm.faces = {{0, 1, 2}};
  g.setMesh(dm);
  const auto m = observedMeshFromDsg(g);
  ASSERT_TRUE(m.has_value());
  ASSERT_EQ(m->classes.size(), 3u);
  EXPECT_EQ(m->classes[0], 1);
  EXPECT_EQ(m->classes[2], ObservedMesh::kUnlabelled);
  EXPECT_NEAR(observeFloor(*m, oneRoom(), EvalConfig{}).fraction(1), 0.5, 0.03);
}

// The layout places/mesh_io.h writes: float xyz, uchar rgb, ushort class_id; uchar/uint faces.
std::string binaryPly(const std::vector<Eigen::Vector3f>& v, const std::vector<std::uint16_t>& cls,
                      const std::vector<std::array<std::uint32_t, 3>>& f) {
  std::string s = "ply\nformat binary_little_endian 1.0\ncomment dsgx\nelement vertex " +
                  std::to_string(v.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                  "property uchar green\nproperty uchar blue\nproperty ushort class_id\n"
                  "element face " + std::to_string(f.size()) +
                  "\nproperty list uchar uint vertex_indices\nend_header\n";
  auto put = [&s](const auto& x) { s.append(reinterpret_cast<const char*>(&x), sizeof(x)); };
  for (std::size_t i = 0; i < v.size(); ++i) {
    put(v[i].x()), put(v[i].y()), put(v[i].z());
    put(std::uint8_t{10}), put(std::uint8_t{20}), put(std::uint8_t{30});
    put(cls[i]);
  }
  for (const auto& t : f) {
    put(std::uint8_t{3});
    for (auto k : t) put(k);
  }
  return s;
}

TEST(PlyReader, BinaryAsPlacesWritesIt) {
  const std::string bytes = binaryPly({{0, 0, 0}, {1, 0, 0.5f}, {1, 2, 0}}, {3, 0xFFFF, 7}, {{0, 1, 2}});
  const ObservedMesh m = parsePlyMesh(bytes, "mesh.ply");
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_DOUBLE_EQ(m.vertices[1].z(), 0.5);
  EXPECT_DOUBLE_EQ(m.vertices[2].y(), 2.0);
  ASSERT_EQ(m.classes.size(), 3u);
  EXPECT_EQ(m.classes[0], 3);
  EXPECT_EQ(m.classes[1], ObservedMesh::kUnlabelled);
  ASSERT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(m.faces[0][2], 2u);
  // Truncated body, out-of-range index, not PLY.
  EXPECT_THROW(parsePlyMesh(bytes.substr(0, bytes.size() - 3), "mesh.ply"), InputError);
  EXPECT_THROW(parsePlyMesh(binaryPly({{0, 0, 0}}, {0}, {{0, 0, 5}}), "m.ply"), InputError);
  try {
    parsePlyMesh("solid stl\n", "x.ply");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.ply"), std::string::npos);
  }
  EXPECT_THROW(readPlyMesh("/nonexistent/mesh.ply"), InputError);
}

TEST(PlyReader, AsciiWithQuadsAndExtraElements) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar int vertex_index\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n0 1\n";
  const ObservedMesh m = parsePlyMesh(text, "quad.ply");
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_TRUE(m.classes.empty());
  ASSERT_EQ(m.faces.size(), 2u);  // fanned
  EXPECT_EQ(m.faces[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
}

}  // namespace
}  // namespace dsgx::eval
