// Topic naming, remaps, QoS presets and the registered ROS 2 type names.
#include <gtest/gtest.h>

#include "common/error.h"
#include "dds/messages.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"

namespace lmsckf::dds {
namespace {

TEST(Topics, RosPrefix) {
  EXPECT_EQ(rosTopic("/cam0/image_raw"), "rt/cam0/image_raw");
  EXPECT_EQ(rosTopic("imu0"), "rt/imu0");
  EXPECT_THROW(rosTopic(""), InputError);
  EXPECT_THROW(rosTopic("/"), InputError);
  EXPECT_THROW(rosTopic("/a//b"), InputError);
  EXPECT_THROW(rosTopic("/a/"), InputError);
  EXPECT_THROW(rosTopic("rt/imu0"), InputError);
}

TEST(Topics, Remaps) {
  Remaps r;
  r.add("/cam0/image_enhanced:=/cam0/image_raw");
  EXPECT_EQ(r.resolve("/cam0/image_enhanced"), "/cam0/image_raw");
  EXPECT_EQ(r.resolve("/imu0"), "/imu0");
  EXPECT_THROW(r.add("nope"), InputError);
  EXPECT_THROW(r.add(":=/x"), InputError);
}

TEST(Types, RegisteredNamesAreRos2s) {
  EXPECT_EQ(sensor_msgs::msg::ImagePubSubType().getName(), std::string("sensor_msgs::msg::dds_::Image_"));
  EXPECT_EQ(sensor_msgs::msg::ImuPubSubType().getName(), std::string("sensor_msgs::msg::dds_::Imu_"));
  EXPECT_EQ(nav_msgs::msg::OdometryPubSubType().getName(), std::string("nav_msgs::msg::dds_::Odometry_"));
  EXPECT_EQ(lmsckf_msgs::msg::TrackedFeaturesPubSubType().getName(),
            std::string("lmsckf_msgs::msg::dds_::TrackedFeatures_"));
}

TEST(Qos, DurabilityIsAlwaysExplicit) {
  namespace f = eprosima::fastdds::dds;
  const auto sensor = writerQos(StreamQos::sensor(false, 5));
  EXPECT_EQ(sensor.durability().kind, f::VOLATILE_DURABILITY_QOS);  // 2.9's writer default is TRANSIENT_LOCAL
  EXPECT_EQ(sensor.reliability().kind, f::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(sensor.history().kind, f::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(sensor.history().depth, 5);
  const auto est = readerQos(StreamQos::estimate(3));
  EXPECT_EQ(est.durability().kind, f::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(est.reliability().kind, f::RELIABLE_RELIABILITY_QOS);
}

TEST(Qos, FromYamlValidates) {
  const auto q = StreamQos::fromYaml(ConfigNode::parse("reliable: false\ndepth: 7\n"), StreamQos::sensor(true, 2));
  EXPECT_FALSE(q.reliable);
  EXPECT_EQ(q.depth, 7);
  EXPECT_THROW(StreamQos::fromYaml(ConfigNode::parse("depth: 0\n"), StreamQos{}), ConfigError);
  EXPECT_THROW(StreamQos::fromYaml(ConfigNode::parse("deep: 3\n"), StreamQos{}), ConfigError);
}

TEST(Participant, ConfigFromYaml) {
  const auto c =
      ParticipantConfig::fromYaml(ConfigNode::parse("domain_id: 17\ntransport: udp\ninitial_peers: [10.0.0.2]\n"));
  EXPECT_EQ(c.domain_id, 17);
  EXPECT_EQ(c.transport, TransportMode::kUdpOnly);
  ASSERT_EQ(c.initial_peers.size(), 1u);
  EXPECT_THROW(ParticipantConfig::fromYaml(ConfigNode::parse("domain_id: 300\n")), ConfigError);
  EXPECT_THROW(ParticipantConfig::fromYaml(ConfigNode::parse("transport: tcp\n")), ConfigError);
  EXPECT_THROW(parseTransportMode("tcp"), InputError);
}

}  // namespace
}  // namespace lmsckf::dds
