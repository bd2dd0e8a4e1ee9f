// The planner's stalled-room rule (planner/src/room_progress.h) on hand-made utility series:
// a room is stalled once the simulated time charged to it reaches the window while its utility
// fell by less than the required share, is kept while its utility falls fast enough, is
// charged only its own time when the robot alternates between rooms, and comes back when its
// utility regrows.
#include <gtest/gtest.h>

#include "room_progress.h"

namespace dsgx::planner::detail {
namespace {

constexpr RoomProgressRule kRule{60.0, 0.05, 0.10};

TEST(RoomProgress, AFlatRoomStallsAfterTheWindowAndNotBefore) {
  RoomProgress progress(kRule);
  progress.charge(1, 1000.0, 0.0);  // the first goal in the room sets the reference
  progress.charge(1, 990.0, 30.0);
  EXPECT_FALSE(progress.stalled(1, 990.0));  // 30 s charged, under the 60 s window
  progress.charge(1, 980.0, 30.0);           // 60 s, 2 % removed < 5 %
  EXPECT_TRUE(progress.stalled(1, 980.0));
  EXPECT_EQ(progress.numStalled(), 1u);
  EXPECT_FALSE(progress.stalled(2, 500.0));  // a room never charged
}

TEST(RoomProgress, ARoomWhoseUtilityFallsIsKeptAndItsReferenceRenewed) {
  RoomProgress progress(kRule);
  progress.charge(1, 1000.0, 0.0);
  progress.charge(1, 900.0, 60.0);  // 10 % in the window: kept, reference 900
  EXPECT_FALSE(progress.stalled(1, 900.0));
  progress.charge(1, 870.0, 60.0);  // 3.3 % of 900 in the next window: stalled
  EXPECT_TRUE(progress.stalled(1, 870.0));
}

TEST(RoomProgress, AlternatingRoomsAreChargedTheirOwnTimeOnly) {
  RoomProgress progress(kRule);
  progress.charge(1, 1000.0, 0.0);
  progress.charge(2, 800.0, 0.0);
  for (int i = 0; i < 3; ++i) {
    progress.charge(1, 1000.0, 15.0);  // 45 s in room 1 in all
    progress.charge(2, 800.0, 15.0);
  }
  EXPECT_FALSE(progress.stalled(1, 1000.0));
  EXPECT_FALSE(progress.stalled(2, 800.0));
  progress.charge(1, 1000.0, 15.0);  // room 1 reaches 60 s, room 2 stays at 45 s
  EXPECT_TRUE(progress.stalled(1, 1000.0));
  EXPECT_FALSE(progress.stalled(2, 800.0));
}

TEST(RoomProgress, AStalledRoomComesBackWhenItsUtilityRegrows) {
  RoomProgress progress(kRule);
  progress.charge(1, 1000.0, 0.0);
  progress.charge(1, 1000.0, 60.0);
  EXPECT_TRUE(progress.stalled(1, 1090.0));   // 9 % more: still stalled
  EXPECT_FALSE(progress.stalled(1, 1110.0));  // 11 % more: new entities, back
  EXPECT_EQ(progress.numStalled(), 0u);
  progress.charge(1, 1110.0, 60.0);  // its record started afresh: this sets the reference
  EXPECT_FALSE(progress.stalled(1, 1110.0));
}

}  // namespace
}  // namespace dsgx::planner::detail
