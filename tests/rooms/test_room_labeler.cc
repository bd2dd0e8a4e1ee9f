// RoomLabeler: labels from the objects under a room's places.
#include <gtest/gtest.h>

#include "dsgx/dsg/dsgx_layout.h"
#include "dsgx/rooms/room_finder.h"
#include "dsgx/rooms/room_labeler.h"
#include "place_fixtures.h"

namespace dsgx::rooms {
namespace {

using dsg::NodeId;

NodeId addObject(dsg::SceneGraph& g, std::uint64_t index, NodeId place, const std::string& name,
                 const nlohmann::json& class_probabilities = nullptr) {
  dsg::ObjectNodeAttributes attrs;
  attrs.name = name;
  attrs.position = g.getNode(place).attributes().position;
  if (!class_probabilities.is_null())
    attrs.metadata[dsg::layout::keys::kClassProbabilities] = class_probabilities;
  const NodeId id = dsg::NodeSymbol(dsg::layout::kObjectPrefix, index);
  g.addNode(dsg::layout::kObjectLayer, id, std::move(attrs));
  g.addEdge(place, id);
  return id;
}

TEST(RoomLabeler, ObjectClassDistribution) {
  RoomLabeler labeler;
  const auto& m = labeler.model();
  dsg::ObjectNodeAttributes o;
  o.name = "bed";
  Eigen::VectorXd p = labeler.objectClassDistribution(o);
  EXPECT_DOUBLE_EQ(p[static_cast<Eigen::Index>(*m.findObjectIndex("bed"))], 1.0);
  o.name = "spaceship";
  p = labeler.objectClassDistribution(o);
  EXPECT_DOUBLE_EQ(p[static_cast<Eigen::Index>(*m.findObjectIndex("other"))], 1.0);
  // Metadata wins over the name; structure classes count as "other"; normalised.
  o.name = "bed";
  o.metadata[dsg::layout::keys::kClassProbabilities] = {{"stove", 0.5}, {"wall", 0.25}, {"other", 0.25}};
  p = labeler.objectClassDistribution(o);
  EXPECT_DOUBLE_EQ(p[static_cast<Eigen::Index>(*m.findObjectIndex("stove"))], 0.5);
  EXPECT_DOUBLE_EQ(p[static_cast<Eigen::Index>(*m.findObjectIndex("other"))], 0.5);
  EXPECT_DOUBLE_EQ(p[static_cast<Eigen::Index>(*m.findObjectIndex("bed"))], 0.0);
  EXPECT_NEAR(p.sum(), 1.0, 1e-12);
}

TEST(RoomLabeler, LabelsTwoRoomsFromTheirObjects) {
  dsg::SceneGraph g;
  const auto a = test::addBoxPlaces(g, {-0.25, -0.25, 3.75, 3.75}, 0.5, 0.25, 0);
  const auto b = test::addBoxPlaces(g, {5.25, -0.25, 9.25, 3.75}, 0.5, 0.25, 100);
  const auto c = test::addBoxPlaces(g, {-0.25, 5.25, 3.75, 9.25}, 0.5, 0.25, 200);
  test::connectPlaces(g, a[7], b[0]);  // a doorway that is a single edge
  test::connectPlaces(g, a[56], c[0]);
  addObject(g, 0, a[10], "bed");
  addObject(g, 1, a[20], "nightstand");
  addObject(g, 2, a[30], "chair");  // generic: does not overturn the bed
  addObject(g, 3, b[10], "box", {{"stove", 0.8}, {"oven", 0.2}});
  addObject(g, 4, b[20], "refrigerator");
  RoomsConfig config;
  config.label_prior = {{"kitchen", 3.0}};
  RoomFinder finder(config);
  finder.update(g);
  ASSERT_EQ(finder.roomIds().size(), 3u);
  const auto* ra = g.getNode(*finder.findRoomOf(a[0])).as<dsg::RoomNodeAttributes>();
  const auto* rb = g.getNode(*finder.findRoomOf(b[0])).as<dsg::RoomNodeAttributes>();
  const auto* rc = g.getNode(*finder.findRoomOf(c[0])).as<dsg::RoomNodeAttributes>();
  EXPECT_EQ(ra->name, "bedroom");
  EXPECT_EQ(ra->metadata.at(dsg::layout::keys::kRoomLabel), "bedroom");
  EXPECT_EQ(rb->name, "kitchen");
  EXPECT_GT(rb->semantic_class_probabilities.at("kitchen"), 0.9);
  double sum = 0;
  for (const auto& [cls, p] : ra->semantic_class_probabilities) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // No objects: the prior (kitchen weight 3, the 15 others 1) and "unknown".
  EXPECT_EQ(rc->name, RoomLabeler::kUnknownLabel);
  const double n = static_cast<double>(finder.labeler().model().roomClasses().size());
  EXPECT_NEAR(rc->semantic_class_probabilities.at("kitchen"), 3.0 / (n - 1.0 + 3.0), 1e-12);
  EXPECT_NEAR(rc->semantic_class_probabilities.at("office"), 1.0 / (n - 1.0 + 3.0), 1e-12);

  // Moving the bed's evidence: a toilet and a sink in room a make it a bathroom next update.
  addObject(g, 5, a[40], "toilet");
  addObject(g, 6, a[41], "sink");
  addObject(g, 7, a[42], "shower");
  finder.update(g);
  EXPECT_EQ(g.getNode(*finder.findRoomOf(a[0])).as<dsg::RoomNodeAttributes>()->name, "bathroom");
}

}  // namespace
}  // namespace dsgx::rooms
