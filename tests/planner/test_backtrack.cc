// DrivenPath (planner/src/backtrack.h): the exploration loop's record of where the robot drove
// and the path back along it, checked on a hand-made L-shaped drive.
#include <gtest/gtest.h>

#include "backtrack.h"

namespace dsgx::planner::detail {
namespace {

// 0.1 m steps: 2 m east along y = 0, then 1 m north along x = 2.
DrivenPath lDrive() {
  DrivenPath d(0.05);
  for (int i = 0; i <= 20; ++i) d.add({0.1 * i, 0.0});
  for (int i = 1; i <= 10; ++i) d.add({2.0, 0.1 * i});
  return d;
}

TEST(DrivenPath, KeepsPositionsAtLeastTheStepApart) {
  DrivenPath d(0.05);
  d.add({0.0, 0.0});
  d.add({0.01, 0.0});  // too close: dropped
  d.add({0.06, 0.0});
  EXPECT_EQ(d.size(), 2u);
}

TEST(DrivenPath, TakesTheWayBackInReverseAndCoversTheLength) {
  DrivenPath d = lDrive();
  const std::vector<Eigen::Vector2d> back = d.takeBack({2.0, 1.0}, 1.5);
  ASSERT_GE(back.size(), 3u);
  EXPECT_TRUE(back.front().isApprox(Eigen::Vector2d(2.0, 1.0)));
  // Back down the north leg to the corner, then west: 1.5 m of the drive ends at (1.5, 0).
  EXPECT_NEAR(back.back().x(), 1.5, 1e-9);
  EXPECT_NEAR(back.back().y(), 0.0, 1e-9);
  double length = 0.0;
  for (std::size_t i = 1; i < back.size(); ++i) {
    length += (back[i] - back[i - 1]).norm();
    // Every point is one the robot drove through: on one of the two legs.
    const Eigen::Vector2d p = back[i];
    EXPECT_TRUE(std::abs(p.y()) < 1e-9 || std::abs(p.x() - 2.0) < 1e-9) << p.transpose();
  }
  EXPECT_NEAR(length, 1.5, 1e-9);
}

TEST(DrivenPath, ASecondBacktrackContinuesFurtherBack) {
  DrivenPath d = lDrive();
  const auto first = d.takeBack({2.0, 1.0}, 1.0);
  ASSERT_FALSE(first.empty());
  EXPECT_TRUE(first.back().isApprox(Eigen::Vector2d(2.0, 0.0)));
  const auto second = d.takeBack(first.back(), 1.0);
  ASSERT_FALSE(second.empty());
  EXPECT_NEAR(second.back().x(), 1.0, 1e-9);
  EXPECT_NEAR(second.back().y(), 0.0, 1e-9);
  // Down to the first position, then nothing is left to go back to.
  const auto third = d.takeBack(second.back(), 5.0);
  ASSERT_FALSE(third.empty());
  EXPECT_TRUE(third.back().isApprox(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_TRUE(d.takeBack(third.back(), 1.0).empty());
}

TEST(DrivenPath, NothingToGoBackToIsEmpty) {
  DrivenPath d(0.05);
  EXPECT_TRUE(d.takeBack({0.0, 0.0}, 1.0).empty());
  d.add({0.0, 0.0});
  EXPECT_TRUE(d.takeBack({0.01, 0.0}, 1.0).empty());
}

}  // namespace
}  // namespace dsgx::planner::detail
