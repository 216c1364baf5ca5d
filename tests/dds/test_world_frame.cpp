// The odometry's new-world-frame flag (dds/world_frame.h): which poses the
// backend marks, and that a planner can read the mark back from the message.
#include <gtest/gtest.h>

#include "dds/conversions.h"
#include "dds/world_frame.h"

namespace {

using lmsckf::OdometryEstimate;
using lmsckf::dds::kNewWorldFramePoses;
using lmsckf::dds::WorldFrameAnnouncer;

/// Feeds `frames` initialized frames (one pose each); returns how many were flagged.
int flaggedOf(WorldFrameAnnouncer& w, int frames) {
  int n = 0;
  for (int i = 0; i < frames; ++i) {
    w.update(true);
    OdometryEstimate o;
    o.pose_covariance = 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
    w.apply(o);
    n += lmsckf::dds::isNewWorldFrame(o) ? 1 : 0;
  }
  return n;
}

TEST(WorldFrame, FirstStartIsNotFlaggedARestartIsAndSoIsAReinitialization) {
  WorldFrameAnnouncer first(false);
  EXPECT_FALSE(first.reinitializing());
  first.update(false);
  EXPECT_EQ(flaggedOf(first, 30), 0);
  EXPECT_EQ(first.worldFrames(), 1);
  // The estimator lost its state and initializes again: a second world frame, flagged.
  first.update(false);
  EXPECT_TRUE(first.reinitializing());
  EXPECT_EQ(flaggedOf(first, 30), kNewWorldFramePoses);
  EXPECT_EQ(first.worldFrames(), 2);
  EXPECT_EQ(first.flaggedPoses(), static_cast<uint64_t>(kNewWorldFramePoses));

  WorldFrameAnnouncer restarted(true);
  EXPECT_TRUE(restarted.reinitializing());
  EXPECT_EQ(flaggedOf(restarted, 4), 4);
  EXPECT_EQ(flaggedOf(restarted, 30), kNewWorldFramePoses - 4);
  EXPECT_FALSE(restarted.reinitializing());
}

TEST(WorldFrame, TheFlagSurvivesTheOdometryMessage) {
  OdometryEstimate o;
  o.t_ns = 1'000'000'000;
  o.pose_covariance = 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_FALSE(
      lmsckf::dds::isNewWorldFrame(lmsckf::dds::fromOdometryMsg(lmsckf::dds::toOdometryMsg(o, "world", "imu0"), "t")));
  lmsckf::dds::markNewWorldFrame(o);
  const OdometryEstimate back = lmsckf::dds::fromOdometryMsg(lmsckf::dds::toOdometryMsg(o, "world", "imu0"), "t");
  EXPECT_TRUE(lmsckf::dds::isNewWorldFrame(back));
  EXPECT_DOUBLE_EQ(back.pose_covariance(5, 5), lmsckf::dds::kNewWorldFrameVariance);
  EXPECT_DOUBLE_EQ(back.pose_covariance(3, 3), 1e-4);  // roll and pitch stay observable: not flagged
}

}  // namespace
