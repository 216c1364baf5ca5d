// OrderedInputs (components/dds/ordered_inputs.h): the order in which the
// tracker and backend feed their cores equals lmsckf_run's (IMU <= frame,
// frame, later IMU), whatever order the three topics arrive in, and a frame
// is released as soon as that order is certain (an IMU sample at its stamp),
// not one IMU period later. Time is passed explicitly: no sleeps.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "dds/ordered_inputs.h"

namespace lmsckf::dds {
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
}

}  // namespace
}  // namespace lmsckf::dds
