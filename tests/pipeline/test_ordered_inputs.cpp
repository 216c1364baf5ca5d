// OrderedInputs (pipeline/ordered_inputs.h): the order in which the
// tracker and backend feed their cores equals lmsckf_run's (IMU <= frame,
// frame, later IMU), whatever order the three topics arrive in, and a frame
// is released as soon as that order is certain (an IMU sample at its stamp),
// not one IMU period later. Time is passed explicitly: no sleeps.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipeline/ordered_inputs.h"
#include "pipeline/stereo_pairer.h"

namespace lmsckf::pipeline {
namespace {

using Inputs = OrderedInputs<int>;
using Clock = Inputs::Clock;
constexpr int64_t kMs = 1'000'000;

ImuSample imu(int64_t t_ns) {
  ImuSample s;
  s.t_ns = t_ns;
  return s;
}

GyroBiasEstimate bias(int64_t t_ns) {
  GyroBiasEstimate b;
  b.t_ns = t_ns;
  b.valid = true;
  return b;
}

// A "now" before every arrival: the timeout never fires, whatever the load.
const Clock::time_point kEarly{};

/// Everything pop() releases at `now`, as "i<ms>" / "f<ms>" tokens.
std::vector<std::string> drain(Inputs& in, Clock::time_point now = kEarly) {
  std::vector<std::string> out;
  Inputs::Event ev;
  while (in.pop(ev, now))
    out.push_back((ev.kind == Inputs::Event::Kind::kImu ? "i" : "f") + std::to_string(ev.t_ns / kMs));
  return out;
}

using Tokens = std::vector<std::string>;

TEST(OrderedInputs, FrameIsReleasedByTheImuSampleAtItsStamp) {
  Inputs in(Inputs::Options{});
  in.pushImu(imu(0));
  in.pushImu(imu(5 * kMs));
  EXPECT_TRUE(in.pushFrame(10 * kMs, 1));
  EXPECT_EQ(drain(in), (Tokens{"i0", "i5"}));  // the sample at 10 ms may still be in flight
  in.pushImu(imu(10 * kMs));
  EXPECT_EQ(drain(in), (Tokens{"i10", "f10"}));  // no need to wait for 15 ms
  in.pushImu(imu(15 * kMs));
  EXPECT_TRUE(drain(in).empty());  // IMU without a frame waiting is held
  EXPECT_EQ(in.pendingImu(), 1u);
}

TEST(OrderedInputs, EarlierRuleWaitsForTheSamplePastTheFrameAndGivesTheSameOrder) {
  Inputs::Options o;
  o.wait_for_next_imu = true;
  Inputs in(o);
  in.pushImu(imu(5 * kMs));
  in.pushImu(imu(10 * kMs));
  in.pushFrame(10 * kMs, 1);
  EXPECT_EQ(drain(in), (Tokens{"i5", "i10"}));
  in.pushImu(imu(15 * kMs));
  EXPECT_EQ(drain(in), (Tokens{"f10"}));
}

TEST(OrderedInputs, FrameBetweenImuStampsWaitsForTheNextSample) {
  Inputs in(Inputs::Options{});
  in.pushImu(imu(0));
  in.pushFrame(3 * kMs, 7);
  EXPECT_EQ(drain(in), (Tokens{"i0"}));
  in.pushImu(imu(5 * kMs));
  EXPECT_EQ(drain(in), (Tokens{"f3"}));  // the 5 ms sample stays for the next frame
  EXPECT_EQ(in.pendingImu(), 1u);
}

TEST(OrderedInputs, FrameArrivingAfterLaterImuStillComesInPipelineOrder) {
  Inputs in(Inputs::Options{});
  for (int64_t t = 0; t <= 20; t += 5) in.pushImu(imu(t * kMs));
  in.pushFrame(10 * kMs, 1);
  EXPECT_EQ(drain(in), (Tokens{"i0", "i5", "i10", "f10"}));
  in.pushFrame(20 * kMs, 2);
  EXPECT_EQ(drain(in), (Tokens{"i15", "i20", "f20"}));
}

TEST(OrderedInputs, WithBiasTheFrameWaitsForTheEstimateOfItsLastSampleAndCarriesIt) {
  Inputs::Options o;
  o.wait_for_bias = true;
  Inputs in(o);
  in.pushImu(imu(5 * kMs));
  in.pushImu(imu(10 * kMs));
  in.pushFrame(10 * kMs, 1);
  in.pushBias(bias(5 * kMs));
  EXPECT_EQ(drain(in), (Tokens{"i5", "i10"}));  // estimate for the 10 ms sample not there yet
  in.pushBias(bias(10 * kMs));
  Inputs::Event ev;
  ASSERT_TRUE(in.pop(ev, kEarly));
  EXPECT_EQ(ev.kind, Inputs::Event::Kind::kFrame);
  ASSERT_TRUE(ev.bias.has_value());
  EXPECT_EQ(ev.bias->t_ns, 10 * kMs);
  EXPECT_FALSE(ev.forced);
}

TEST(OrderedInputs, TimeoutForcesAFrameOutAndSaysSo) {
  Inputs::Options o;
  o.max_wait = std::chrono::milliseconds(200);
  Inputs in(o);
  in.pushImu(imu(0));
  in.pushFrame(10 * kMs, 1);
  ASSERT_TRUE(in.deadline().has_value());
  EXPECT_EQ(drain(in, *in.deadline() - std::chrono::milliseconds(1)), (Tokens{"i0"}));
  Inputs::Event ev;
  ASSERT_TRUE(in.pop(ev, *in.deadline()));
  EXPECT_EQ(ev.kind, Inputs::Event::Kind::kFrame);
  EXPECT_TRUE(ev.forced);
}

TEST(OrderedInputs, OutOfOrderSamplesAndFramesAreCountedDrops) {
  Inputs in(Inputs::Options{});
  EXPECT_TRUE(in.pushImu(imu(10 * kMs)));
  EXPECT_FALSE(in.pushImu(imu(10 * kMs)));
  EXPECT_TRUE(in.pushFrame(10 * kMs, 1));
  EXPECT_FALSE(in.pushFrame(5 * kMs, 2));
  EXPECT_EQ(in.drops(), 2u);
  EXPECT_EQ(drain(in), (Tokens{"i10", "f10"}));
  EXPECT_FALSE(in.pushFrame(10 * kMs, 3));  // already released
  EXPECT_EQ(in.drops(), 3u);
  EXPECT_EQ(in.frameDrops(), 2u);  // the IMU sample is not a frame
}

TEST(OrderedInputs, FramesBeyondMaxFramesDropTheOldestCounted) {
  Inputs::Options o;
  o.max_frames = 2;
  Inputs in(o);
  for (int i = 1; i <= 3; ++i) EXPECT_TRUE(in.pushFrame(i * 10 * kMs, i));
  EXPECT_EQ(in.frameDrops(), 1u);
  EXPECT_EQ(in.pendingFrames(), 2u);  // pushed = dropped + pending: every frame is accounted for
}

TEST(OrderedInputs, EndOfStreamReleasesTheWaitingFrameAndTheRemainingImu) {
  Inputs in(Inputs::Options{});
  in.pushImu(imu(0));
  in.pushFrame(3 * kMs, 1);
  EXPECT_EQ(drain(in), (Tokens{"i0"}));  // no sample at or after 3 ms yet
  in.endOfStream();
  Inputs::Event ev;
  ASSERT_TRUE(in.pop(ev, kEarly));
  EXPECT_EQ(ev.kind, Inputs::Event::Kind::kFrame);
  EXPECT_TRUE(ev.forced);  // released without its IMU sample, and says so
  Inputs held(Inputs::Options{});
  held.pushImu(imu(5 * kMs));
  held.pushImu(imu(10 * kMs));
  EXPECT_TRUE(drain(held).empty());  // IMU without a frame waiting is held ...
  held.endOfStream();
  EXPECT_EQ(drain(held), (Tokens{"i5", "i10"}));  // ... until the stream ends
}

TEST(StereoPairer, JoinsHalvesByStampInEitherOrderAndDropsHalvesThatCanNoLongerComplete) {
  StereoPairer p;
  const cv::Mat a(4, 6, CV_8UC1, cv::Scalar(1)), b(4, 6, CV_8UC1, cv::Scalar(2));
  EXPECT_FALSE(p.push(1, 10 * kMs, b).has_value());
  const auto first = p.push(0, 10 * kMs, a);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->t_ns, 10 * kMs);
  EXPECT_EQ(first->cam0.at<uint8_t>(0, 0), 1);
  EXPECT_EQ(first->cam1.at<uint8_t>(0, 0), 2);
  // A left half at 20 ms whose right never comes, then a full pair at 30 ms: 20 ms is dropped.
  EXPECT_FALSE(p.push(0, 20 * kMs, a).has_value());
  EXPECT_FALSE(p.push(0, 30 * kMs, a).has_value());
  const auto third = p.push(1, 30 * kMs, cv::Mat());  // "no right image"
  ASSERT_TRUE(third.has_value());
  EXPECT_FALSE(third->hasCam1());
  EXPECT_EQ(p.drops(), 1u);
  EXPECT_FALSE(p.push(1, 20 * kMs, b).has_value());  // older than the last pair: dropped
  EXPECT_EQ(p.drops(), 2u);
}

TEST(StereoPairer, KeepsAtMostMaxPendingUnmatchedHalves) {
  StereoPairer p(2);
  const cv::Mat a(2, 2, CV_8UC1, cv::Scalar(0));
  for (int k = 1; k <= 5; ++k) EXPECT_FALSE(p.push(0, k * kMs, a).has_value());
  EXPECT_EQ(p.drops(), 3u);
  EXPECT_TRUE(p.push(1, 5 * kMs, a).has_value());
  EXPECT_EQ(p.drops(), 4u);  // the 4 ms half can no longer complete
}

}  // namespace
}  // namespace lmsckf::pipeline
