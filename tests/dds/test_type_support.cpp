// The type support Fast DDS calls on every received sample (MsgTraits<Msg>::
// PubSubType, messages.h): a malformed payload is rejected (false: Fast DDS
// drops the sample), never thrown into the middleware's listener thread.
// The payloads are the inputs on which fuzz_dds_* found the generated code
// throwing (tests/fuzz/regressions/dds_*).
#include <fastrtps/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "dds/conversions.h"
#include "dds/messages.h"

namespace lmsckf::dds {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

SerializedPayload_t payloadOf(const std::vector<uint8_t>& bytes) {
  SerializedPayload_t p(static_cast<uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<uint32_t>(bytes.size());
  return p;
}

template <typename Msg>
SerializedPayload_t serialized(Msg msg) {
  typename MsgTraits<Msg>::PubSubType type;
  SerializedPayload_t p(type.getSerializedSizeProvider(&msg)());
  EXPECT_TRUE(type.serialize(&msg, &p));
  return p;
}

TEST(TypeSupport, BadEncapsulationIsRejectedNotThrown) {
  // RTPS encapsulation: {0x00, 0x01 = CDR_LE}, options. 0x36 is no CDR kind;
  // a non-zero first byte is not CDR at all. Both made fastcdr throw
  // BadParamException out of the generated deserialize() (the fuzzers' inputs).
  for (const std::vector<uint8_t>& bytes :
       {std::vector<uint8_t>{0x00, 0x36, 0x00, 0x00, 1, 2, 3, 4}, std::vector<uint8_t>{0x80, 0x01, 0x00, 0x00, 1, 2}}) {
    SerializedPayload_t p = payloadOf(bytes);
    sensor_msgs::msg::Imu imu;
    bool ok = true;
    EXPECT_NO_THROW(ok = MsgTraits<sensor_msgs::msg::Imu>::PubSubType().deserialize(&p, &imu));
    EXPECT_FALSE(ok);
    sensor_msgs::msg::Image image;
    ok = true;
    EXPECT_NO_THROW(ok = MsgTraits<sensor_msgs::msg::Image>::PubSubType().deserialize(&p, &image));
    EXPECT_FALSE(ok);
  }
}

TEST(TypeSupport, BoolThatIsNeitherZeroNorOneIsRejected) {
  GyroBiasEstimate b;
  b.t_ns = 1403715273262142976;
  b.valid = true;
  SerializedPayload_t p = serialized(toGyroBiasMsg(b, "imu0"));
  lmsckf_msgs::msg::GyroBias back;
  ASSERT_TRUE(MsgTraits<lmsckf_msgs::msg::GyroBias>::PubSubType().deserialize(&p, &back));
  EXPECT_TRUE(back.valid());
  // `valid` is the last byte of the CDR stream.
  ASSERT_EQ(p.data[p.length - 1], 1);
  p.data[p.length - 1] = 7;
  bool ok = true;
  EXPECT_NO_THROW(ok = MsgTraits<lmsckf_msgs::msg::GyroBias>::PubSubType().deserialize(&p, &back));
  EXPECT_FALSE(ok);
}

TEST(TypeSupport, TruncatedPayloadIsRejected) {
  ImuSample s;
  s.t_ns = 1403715273262142976;
  SerializedPayload_t p = serialized(toImuMsg(s, "imu0"));
  p.length /= 2;
  sensor_msgs::msg::Imu imu;
  bool ok = true;
  EXPECT_NO_THROW(ok = MsgTraits<sensor_msgs::msg::Imu>::PubSubType().deserialize(&p, &imu));
  EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace lmsckf::dds
