// /lmsckf/odometry's transient-local history (dds/world_frame.h, kOdometryHistoryDepth): a planner that
// discovers a restarted backend late - here 4.5 s of poses after its first one, more than a participant
// announcement period - still gets every pose flagged as a new world frame, in order.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "dds/conversions.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "dds/world_frame.h"
#include "shm_only.h"

namespace lmsckf::dds {
namespace {

using namespace std::chrono_literals;

TEST(OdometryHistory, AReaderMatchingARestartedBackendLateStillGetsEveryFlaggedPose) {
  const std::string topic_name = "rt/test_odometry_history_" + std::to_string(getpid()) + "/odometry";
  Participant backend(shmOnlyConfig("restarted_backend", 71));
  Writer<nav_msgs::msg::Odometry> out(backend, topic_name, StreamQos::estimate(kOdometryHistoryDepth));
  WorldFrameAnnouncer world(/*restarted=*/true);
  world.update(true);
  constexpr int kPublished = 90;  // 4.5 s at 20 Hz
  for (int k = 0; k < kPublished; ++k) {
    OdometryEstimate o;
    o.t_ns = 1'000'000'000LL + k * 50'000'000LL;
    world.apply(o);
    ASSERT_TRUE(out.write(toOdometryMsg(o, "world", "imu0")));
  }

  // The planner's participant comes up only now.
  Participant planner(shmOnlyConfig("planner", 71));
  std::mutex m;
  std::condition_variable cv;
  std::vector<OdometryEstimate> got;
  Reader<nav_msgs::msg::Odometry> in(planner, topic_name, StreamQos::estimate(kOdometryHistoryDepth),
                                     [&](const nav_msgs::msg::Odometry& msg, const fdds::SampleInfo&) {
                                       std::lock_guard<std::mutex> lock(m);
                                       got.push_back(fromOdometryMsg(msg, "odometry"));
                                       cv.notify_all();
                                     });
  std::unique_lock<std::mutex> lock(m);
  ASSERT_TRUE(cv.wait_for(lock, 20s, [&] { return got.size() >= static_cast<size_t>(kPublished); }))
      << "received " << got.size() << " of " << kPublished;
  int flagged = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].t_ns, 1'000'000'000LL + static_cast<int64_t>(i) * 50'000'000LL) << "pose " << i;
    flagged += isNewWorldFrame(got[i]) ? 1 : 0;
    EXPECT_EQ(isNewWorldFrame(got[i]), i < static_cast<size_t>(kNewWorldFramePoses)) << "pose " << i;
  }
  EXPECT_EQ(flagged, kNewWorldFramePoses);
}

}  // namespace
}  // namespace lmsckf::dds
