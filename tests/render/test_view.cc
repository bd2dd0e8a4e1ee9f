// The layered 3D view rendered offscreen through EGL (Mesa's llvmpipe in CI, no display):
// nodes of a small hand-built scene graph must appear, in their colours, at the pixels the
// camera model projects them to, with the background elsewhere.
#include <gtest/gtest.h>

#include <cmath>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsg_io.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/render/gl/scene_renderer.h"

// Under LeakSanitizer: Mesa's llvmpipe keeps a few blocks its JIT-compiled shader code
// allocated (frames "<unknown module>", 448 bytes for four contexts) past context
// destruction; no suppression pattern can name JIT code, so leak detection is off for this one
// binary. AddressSanitizer's other checks (overflows, use after free) stay on.
extern "C" const char* __lsan_default_options() { return "detect_leaks=0"; }

namespace dsgx::render::gl {
namespace {

using dsg::NodeSymbol;
namespace layout = dsg::layout;

dsg::NodeId P(int i) { return NodeSymbol(layout::kPlacePrefix, i); }
const dsg::NodeId kRoom = NodeSymbol(layout::kRoomPrefix, 0);
const dsg::NodeId kObject = NodeSymbol(layout::kObjectPrefix, 0);
const dsg::NodeId kBuilding = NodeSymbol(layout::kBuildingPrefix, 0);

// Places at (0,0), (3,0), (0,3) under a room at (1.5, 1.5); a bed at (3, 3); the building.
dsg::SceneGraph smallGraph() {
  dsg::SceneGraph g;
  const Eigen::Vector3d places[3] = {{0, 0, 1}, {3, 0, 1}, {0, 3, 1}};
  for (int i = 0; i < 3; ++i) {
    dsg::PlaceNodeAttributes a;
    a.position = places[i];
    a.distance = 0.5;
    g.addNode(layout::kPlaceLayer, P(i), std::move(a));
  }
  dsg::RoomNodeAttributes room;
  room.position = {1.5, 1.5, 1.0};
  room.name = "kitchen";
  g.addNode(layout::kRoomLayer, kRoom, std::move(room));
  dsg::ObjectNodeAttributes bed;
  bed.position = {3, 3, 0.4};
  bed.name = "bed";
  bed.bounding_box.type = dsg::BoundingBox::Type::kObb;
  bed.bounding_box.center = bed.position;
  bed.bounding_box.dimensions = {1.0, 0.6, 0.8};
  g.addNode(layout::kObjectLayer, kObject, std::move(bed));
  dsg::SemanticNodeAttributes building;
  building.position = {1.5, 1.5, 1.0};
  building.name = "building";
  g.addNode(layout::kBuildingLayer, kBuilding, std::move(building));
  g.addEdge(P(0), P(1));
  g.addEdge(P(0), P(2));
  for (int i = 0; i < 3; ++i) g.addEdge(kRoom, P(i));
  g.addEdge(P(1), kObject);
  g.addEdge(kBuilding, kRoom);
  return g;
}

// Flat colours (ambient 1) so that a pixel's colour is the node's exactly.
ViewConfig flatConfig() {
  ViewConfig c;
  c.ambient = 1.0;
  c.place_radius_m = 0.3;
  c.object_radius_m = 0.2;
  c.place_edge_px = 40.0;
  c.box_edge_px = 20.0;
  return c;
}

testing::AssertionResult near(const RgbaImage& img, const Eigen::Vector2d& px, Rgb8 want, int tol = 3) {
  const int x = static_cast<int>(std::floor(px.x())), y = static_cast<int>(std::floor(px.y()));
  if (x < 0 || y < 0 || x >= img.width || y >= img.height)
    return testing::AssertionFailure() << "pixel (" << x << ", " << y << ") outside the image";
  const std::uint8_t* p = img.pixel(x, y);
  for (int k = 0; k < 3; ++k)
    if (std::abs(int(p[k]) - int(want[k])) > tol)
      return testing::AssertionFailure() << "pixel (" << x << ", " << y << ") is (" << int(p[0]) << ", "
                                         << int(p[1]) << ", " << int(p[2]) << "), want (" << int(want[0])
                                         << ", " << int(want[1]) << ", " << int(want[2]) << ")";
  return testing::AssertionSuccess();
}

Eigen::Vector2d projected(const ViewCamera& cam, const Eigen::Vector3d& p, int w, int h) {
  const auto px = cam.project(p, w, h);
  EXPECT_TRUE(px.has_value());
  return px.value_or(Eigen::Vector2d(-1, -1));
}

TEST(View, TopDownShowsPlacesObjectsAndEdgesInTheirColours) {
  const ViewConfig cfg = flatConfig();
  LayerSet layers = LayerSet::parse("places,objects");
  const ViewScene scene = buildViewScene(smallGraph(), nullptr, cfg, layers);
  EXPECT_EQ(scene.spheres.size(), 4u);
  SceneRenderer renderer(cfg);
  renderer.setScene(scene);
  const int w = 320, h = 240;
  const ViewCamera cam = topCamera(scene.bounds(), double(w) / h);
  const RgbaImage img = renderer.render(cam, w, h);
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  const double lift = cfg.layer_height_m.places_m;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d p = smallGraph().getNode(P(i)).attributes().position + Eigen::Vector3d(0, 0, lift);
    EXPECT_TRUE(near(img, projected(cam, p, w, h), roomColor(0))) << "place " << i;
  }
  const Rgb8 bed = mesh::classColor(mesh::classFromName("bed"));
  EXPECT_TRUE(near(img, projected(cam, {3, 3, 0.4}, w, h), bed));
  // A box edge: the bed's side at x = 3.5 seen from above.
  EXPECT_TRUE(near(img, projected(cam, {3.5, 3.0, 0.8}, w, h), bed, 10));
  // The place edge p0-p1 at its midpoint, grey.
  EXPECT_TRUE(near(img, projected(cam, {1.5, 0, 1 + lift}, w, h), {90, 90, 90}));
  // Background where nothing is drawn.
  EXPECT_TRUE(near(img, projected(cam, {1.5, 1.5, 1 + lift}, w, h), kBackground, 0));
  EXPECT_TRUE(near(img, projected(cam, {2.2, 2.2, 1 + lift}, w, h), kBackground, 0));
}

TEST(View, OrbitPerspectiveProjectsTheRoomWhereItIsDrawn) {
  ViewConfig cfg = flatConfig();
  cfg.room_radius_m = 0.5;
  const dsg::SceneGraph g = smallGraph();
  const ViewScene scene = buildViewScene(g, nullptr, cfg, LayerSet::parse("rooms,places"));
  SceneRenderer renderer(cfg);
  renderer.setScene(scene);
  const int w = 640, h = 480;
  const ViewCamera cam = orbitCamera(scene.bounds(), double(w) / h, cfg.fov_y_deg, -60.0, 40.0);
  const RgbaImage img = renderer.render(cam, w, h);
  const Eigen::Vector3d room(1.5, 1.5, 1.0 + cfg.layer_height_m.rooms_m);
  EXPECT_TRUE(near(img, projected(cam, room, w, h), roomColor(0)));
  // Everything drawn is inside the picture: the border rows are background.
  for (int x = 0; x < w; x += 7) {
    EXPECT_TRUE(near(img, {x + 0.5, 0.5}, kBackground, 0));
    EXPECT_TRUE(near(img, {x + 0.5, h - 0.5}, kBackground, 0));
  }
  // The room's label ("kitchen", dark text on a light box) sits above the room.
  const Eigen::Vector2d px = projected(cam, room, w, h);
  int dark = 0;
  for (int y = static_cast<int>(px.y()) - 60; y < static_cast<int>(px.y()); ++y)
    for (int x = static_cast<int>(px.x()) - 60; x < static_cast<int>(px.x()) + 60; ++x)
      if (x >= 0 && y >= 0 && x < w && y < h && img.pixel(x, y)[0] < 80 && img.pixel(x, y)[1] < 80) ++dark;
  EXPECT_GT(dark, 20);
}

TEST(View, MeshIsColouredByClassAndHiddenClassesAreNotDrawn) {
  ViewMesh m;  // a 4 m x 4 m floor quad at z = 0
  m.vertices = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  const std::uint16_t floor = mesh::classFromName("floor").value;
  m.classes = {floor, floor, floor, floor};
  ViewConfig cfg = flatConfig();
  const dsg::SceneGraph empty;
  const ViewScene scene = buildViewScene(empty, &m, cfg);
  ASSERT_EQ(scene.mesh.indices.size(), 6u);
  SceneRenderer renderer(cfg);
  renderer.setScene(scene);
  const int w = 200, h = 100;
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(-3, -3, 0), Eigen::Vector3d(3, 3, 0));
  const ViewCamera cam = topCamera(bounds, double(w) / h);
  const RgbaImage img = renderer.render(cam, w, h);
  EXPECT_TRUE(near(img, projected(cam, {0.3, -0.7, 0}, w, h), mesh::classColor(mesh::ClassId{floor})));
  EXPECT_TRUE(near(img, projected(cam, {2.6, 0, 0}, w, h), kBackground, 0));
  cfg.mesh_hidden_classes = {"floor"};
  EXPECT_TRUE(buildViewScene(empty, &m, cfg).mesh.indices.empty());
}

TEST(View, TurntableFramesDifferAndRepeatExactly) {
  const ViewConfig cfg = flatConfig();
  const ViewScene scene = buildViewScene(smallGraph(), nullptr, cfg);
  SceneRenderer renderer(cfg);
  renderer.setScene(scene);
  const auto b = scene.bounds();
  const RgbaImage a = renderer.render(orbitCamera(b, 1.5, 35, 0, 40), 150, 100);
  const RgbaImage a2 = renderer.render(orbitCamera(b, 1.5, 35, 0, 40), 150, 100);
  const RgbaImage c = renderer.render(orbitCamera(b, 1.5, 35, 90, 40), 150, 100);
  EXPECT_EQ(a.rgba, a2.rgba);
  EXPECT_NE(a.rgba, c.rgba);
}

TEST(View, BadInputIsAnInputError) {
  EXPECT_THROW(dsg::parseDsg("{\"nodes\": [", "bad.json"), InputError);
  // A node in a layer the view does not know (layer 7).
  const dsg::LayerKey seven(static_cast<dsg::LayerId>(7));
  dsg::SceneGraph g({seven}, {{"SEVEN", seven}});
  g.addNode(seven, NodeSymbol('x', 1), dsg::NodeAttributes{});
  try {
    buildViewScene(g, nullptr, ViewConfig{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x1"), std::string::npos) << e.what();
  }
  ViewMesh m;
  m.vertices = {{0, 0, 0}};
  m.faces = {{0, 0, 5}};
  EXPECT_THROW(buildViewScene(dsg::SceneGraph{}, &m, ViewConfig{}), InputError);
  EXPECT_THROW(LayerSet::parse("mesh,walls"), InputError);
  EXPECT_THROW(parsePoseCamera("1,2,3", 35), InputError);
  EXPECT_THROW(parsePoseCamera("1,2,3,x,0", 35), InputError);
  EXPECT_NO_THROW(parsePoseCamera("1, 2, 3, 45, -30", 35));
  ViewConfig bad_font;
  bad_font.label_font = "/nonexistent/font.ttf";
  EXPECT_THROW(SceneRenderer{bad_font}, InputError);
}

}  // namespace
}  // namespace dsgx::render::gl
