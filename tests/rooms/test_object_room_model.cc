// ObjectRoomModel: row normalisation, the posterior worked by hand, errors naming the class.
#include <gtest/gtest.h>

#include <cmath>

#include "dsgx/core/error.h"
#include "dsgx/mesh/labels.h"
#include "dsgx/rooms/object_room_model.h"

namespace dsgx::rooms {
namespace {

Eigen::VectorXd oneHot(const ObjectRoomModel& m, const std::string& cls) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.objectClasses().size()));
  v[static_cast<Eigen::Index>(*m.findObjectIndex(cls))] = 1.0;
  return v;
}

TEST(ObjectRoomModel, DefaultRowsAreNormalisedAndCoverGroundTruthLabels) {
  const auto m = ObjectRoomModel::defaults();
  std::size_t structure = 0;
  for (std::size_t i = 0; i < mesh::classCount(); ++i)
    structure += mesh::isStructure(mesh::ClassId{static_cast<std::uint16_t>(i)}) ? 1 : 0;
  EXPECT_EQ(m.objectClasses().size(), mesh::classCount() - structure);
  EXPECT_EQ(m.objectClasses().front(), "bed");
  EXPECT_EQ(m.objectClasses().back(), "other");
  for (Eigen::Index r = 0; r < m.matrix().cols(); ++r) {
    EXPECT_NEAR(m.matrix().col(r).sum(), 1.0, 1e-12) << m.roomClasses()[r];
    EXPECT_GT(m.matrix().col(r).minCoeff(), 0.0) << m.roomClasses()[r];
  }
  for (const char* label : {"kitchen", "bedroom", "bathroom", "living_room", "corridor", "office",
                            "meeting_room", "storage", "balcony", "terrace", "hall",
                            "dining_room", "toilet", "laundry", "open_office", "garage"})
    EXPECT_TRUE(m.findRoomIndex(label)) << label;
  EXPECT_TRUE(std::is_sorted(m.roomClasses().begin(), m.roomClasses().end()));
  // Defining objects are most likely in their room.
  EXPECT_GT(m.probability("bed", "bedroom"), m.probability("bed", "kitchen"));
  EXPECT_GT(m.probability("toilet", "bathroom"), m.probability("toilet", "office"));
  EXPECT_EQ(m.probability("wall", "bedroom"), 0.0);
  EXPECT_THROW(m.probability("bed", "spaceship"), NotFoundError);
  EXPECT_TRUE(m.isRoomDetermining("bed", 10.0));
  EXPECT_FALSE(m.isRoomDetermining("other", 1.5));
}

TEST(ObjectRoomModel, PosteriorMatchesHandComputationOnTwoByTwo) {
  // Two rooms over two listed classes; the other 44 object classes get the floor.
  const double floor = 0.001;
  ObjectRoomModel m({{"kitchen", {{"stove", 3}, {"bed", 1}}}, {"bedroom", {{"stove", 1}, {"bed", 3}}}},
                    floor);
  ASSERT_EQ(m.roomClasses(), (std::vector<std::string>{"bedroom", "kitchen"}));
  const std::size_t n = m.objectClasses().size();
  // Row before renormalisation: 0.75, 0.25, floor x (n - 2).
  const double z = 1.0 + floor * static_cast<double>(n - 2);
  EXPECT_NEAR(m.probability("stove", "kitchen"), 0.75 / z, 1e-12);
  EXPECT_NEAR(m.probability("bed", "kitchen"), 0.25 / z, 1e-12);
  EXPECT_NEAR(m.probability("sofa", "kitchen"), floor / z, 1e-12);
  // Two stoves and a bed: P(kitchen) ∝ 0.75^2 * 0.25, P(bedroom) ∝ 0.25^2 * 0.75.
  const auto post = m.roomPosterior({oneHot(m, "stove"), oneHot(m, "stove"), oneHot(m, "bed")});
  EXPECT_NEAR(post[1], 0.75 * 0.75 * 0.25 / (0.75 * 0.75 * 0.25 + 0.25 * 0.25 * 0.75), 1e-12);
  EXPECT_NEAR(post.sum(), 1.0, 1e-12);
  // A soft object: P(stove) = 0.5, P(bed) = 0.5 gives equal likelihoods.
  Eigen::VectorXd soft = 0.5 * oneHot(m, "stove") + 0.5 * oneHot(m, "bed");
  EXPECT_NEAR(m.roomPosterior({soft})[0], 0.5, 1e-12);
  // Empty input: uniform; with a prior: the prior.
  EXPECT_NEAR(m.roomPosterior({})[0], 0.5, 1e-12);
  EXPECT_NEAR(m.roomPosterior({}, Eigen::Vector2d(1.0, 3.0))[1], 0.75, 1e-12);
  EXPECT_THROW(m.roomPosterior({Eigen::VectorXd::Ones(3)}), InputError);
}

TEST(ObjectRoomModel, BadTablesNameTheClass) {
  auto message = [](const ObjectRoomModel::Table& t) {
    try {
      ObjectRoomModel m(t, 0.001);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({{"kitchen", {{"spaceship", 1.0}}}}).find("spaceship"), std::string::npos);
  EXPECT_NE(message({{"kitchen", {{"wall", 1.0}}}}).find("wall"), std::string::npos);
  const std::string neg = message({{"kitchen", {{"bed", 1.0}}}, {"bedroom", {{"bed", -1.0}}}});
  EXPECT_NE(neg.find("bedroom"), std::string::npos);
  EXPECT_NE(neg.find("bed"), std::string::npos);
  EXPECT_NE(message({{"kitchen", {{"bed", std::nan("")}}}}).find("kitchen"), std::string::npos);
  EXPECT_FALSE(message({}).empty());
  EXPECT_THROW(ObjectRoomModel({{"kitchen", {}}}, 0.5), InputError);
}

}  // namespace
}  // namespace dsgx::rooms
