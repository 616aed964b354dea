// checkpoint_interval_test.cc: the interval between a running job's periodic checkpoints:
// the operator's --checkpoint-every while a checkpoint is cheap, longer once it costs more
// than CheckpointInterval::kMaxShare of the job's time.
#include <gtest/gtest.h>

#include "server/checkpoint_interval.h"

namespace magfilt {
namespace {

TEST(CheckpointInterval, ACheapCheckpointKeepsTheOperatorsInterval) {
  const CheckpointInterval c{60};
  // 10 ms (a few thousand particles) is 0.02 % of 60 s
  EXPECT_DOUBLE_EQ(c.after(0.01), 60);
  EXPECT_DOUBLE_EQ(c.after(0), 60);
  EXPECT_DOUBLE_EQ(c.after(-1), 60);  // a clock that went back costs nothing
}

TEST(CheckpointInterval, ACostlyCheckpointTakesAtMostItsShareOfTheTime) {
  const CheckpointInterval c{60};
  // 6 s (about 1e6 particles) every 60 s would be 10 % of the run
  const double cost = 6;
  const double next = c.after(cost);
  EXPECT_GT(next, 60);
  EXPECT_NEAR(cost / (cost + next), CheckpointInterval::kMaxShare, 1e-4);
  // no more than needed: the share is met with equality, not exceeded
  EXPECT_DOUBLE_EQ(next, cost / CheckpointInterval::kMaxShare);
}

TEST(CheckpointInterval, AShortOperatorIntervalIsStretchedToTheShare) {
  const CheckpointInterval c{0.2};
  EXPECT_DOUBLE_EQ(c.after(0.0005), 0.2);
  EXPECT_DOUBLE_EQ(c.after(0.01), 0.01 / CheckpointInterval::kMaxShare);
}

}  // namespace
}  // namespace magfilt
