#include "gk/processes/recording_pace.hpp"

#include <gtest/gtest.h>

namespace gk {

// Frames play as long after the first as they were recorded (issue 18 item 2's recording at 60 fps).
TEST(RecordingPace, KeepsTheRecordedSpacing) {
  RecordingPace pace(1.0 / 60.0, 1.0);
  EXPECT_DOUBLE_EQ(pace.next(100.0).offset, 0.0);
  EXPECT_DOUBLE_EQ(pace.next(100.5).offset, 0.5);
  const RecordingPace::Step s = pace.next(101.25);
  EXPECT_DOUBLE_EQ(s.offset, 1.25);
  EXPECT_FALSE(s.jump);
}

// A timestamp that jumps an hour ahead, or back, is played one frame period later and said,
// not waited out: run --bag --seconds 5 hung with torque on behind such a jump.
TEST(RecordingPace, PlaysOnAcrossAJump) {
  const double period = 1.0 / 60.0;
  RecordingPace pace(period, 1.0);
  (void)pace.next(10.0);
  const RecordingPace::Step ahead = pace.next(3610.0);
  ASSERT_TRUE(ahead.jump);
  EXPECT_DOUBLE_EQ(*ahead.jump, 3600.0);
  EXPECT_NEAR(ahead.offset, period, 1e-9);
  EXPECT_NEAR(pace.next(3610.5).offset, period + 0.5, 1e-9);  // and on at the recorded pace
  const RecordingPace::Step back = pace.next(5.0);
  ASSERT_TRUE(back.jump);
  EXPECT_LT(*back.jump, 0.0);
  EXPECT_NEAR(back.offset, 2.0 * period + 0.5, 1e-9);
}

} // namespace gk
