// Nearest-place attachment on hand-made graphs with known answers.
#include <gtest/gtest.h>

#include "dsgx/core/error.h"
#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/objects/place_attachment.h"

namespace dsgx::objects {
namespace {

dsg::NodeId addPlace(dsg::SceneGraph& g, std::uint64_t i, const Eigen::Vector3d& p, double r) {
  dsg::PlaceNodeAttributes a;
  a.position = p;
  a.distance = r;
  const dsg::NodeId id = dsg::NodeSymbol('p', i);
  g.addNode(dsg::layout::kPlaceLayer, id, a);
  return id;
}

dsg::NodeId addObject(dsg::SceneGraph& g, std::uint64_t i, const Eigen::Vector3d& p) {
  dsg::ObjectNodeAttributes a;
  a.position = p;
  const dsg::NodeId id = dsg::NodeSymbol('O', i);
  g.addNode(dsg::layout::kObjectLayer, id, a);
  return id;
}

TEST(PlaceAttachment, PrefersTheSphereContainingTheCentroid) {
  dsg::SceneGraph g;
  // Centroid at the origin. A: 1.2 m above, radius 1.5 (contains it). B: 0.9 m away sideways,
  // radius 0.3 (nearer, but does not contain it).
  const auto a = addPlace(g, 0, {0.0, 0.0, 1.2}, 1.5);
  const auto b = addPlace(g, 1, {0.9, 0.0, 0.0}, 0.3);
  EXPECT_EQ(nearestPlaceForObject(g, Eigen::Vector3d::Zero(), 10.0), a);
  // Without any containing sphere, the nearest centre wins.
  g.removeNode(a);
  EXPECT_EQ(nearestPlaceForObject(g, Eigen::Vector3d::Zero(), 10.0), b);
  EXPECT_FALSE(nearestPlaceForObject(g, Eigen::Vector3d::Zero(), 0.5));
}

TEST(PlaceAttachment, TiesGoToTheSmallerIdAndOnlyPlacesCount) {
  dsg::SceneGraph g;
  addObject(g, 7, {1.0, 0.0, 0.0});  // an object is not a place
  const auto p2 = addPlace(g, 2, {1.0, 0.0, 0.0}, 0.1);
  addPlace(g, 3, {-1.0, 0.0, 0.0}, 0.1);
  EXPECT_EQ(nearestPlaceForObject(g, Eigen::Vector3d::Zero(), 10.0), p2);
}

TEST(PlaceAttachment, ReplacesTheParentAndDropsAStaleOne) {
  dsg::SceneGraph g;
  const auto o = addObject(g, 0, {0.0, 0.0, 0.0});
  EXPECT_FALSE(attachToNearestPlace(g, o, 5.0));  // no places: unattached
  EXPECT_FALSE(g.parent(o));
  const auto far = addPlace(g, 0, {3.0, 0.0, 0.0}, 0.5);
  EXPECT_TRUE(attachToNearestPlace(g, o, 5.0));
  EXPECT_EQ(g.parent(o), far);
  const auto near = addPlace(g, 1, {1.0, 0.0, 0.0}, 0.5);
  EXPECT_TRUE(attachToNearestPlace(g, o, 5.0));
  EXPECT_EQ(g.parent(o), near);
  EXPECT_FALSE(g.hasEdge(far, o));
  // Places farther than the limit: the old parent edge goes.
  EXPECT_FALSE(attachToNearestPlace(g, o, 0.5));
  EXPECT_FALSE(g.parent(o));
  EXPECT_THROW(attachToNearestPlace(g, dsg::NodeSymbol('O', 99), 5.0), NotFoundError);
}

}  // namespace
}  // namespace dsgx::objects
