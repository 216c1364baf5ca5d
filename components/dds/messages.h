#pragma once
// The generated message types and their PubSubTypes, with a trait mapping a
// message to its TypeSupport (used by the Writer/Reader templates).
#include "builtin_interfaces/msg/TimePubSubTypes.h"
#include "geometry_msgs/msg/PoseWithCovariancePubSubTypes.h"
#include "geometry_msgs/msg/TwistWithCovariancePubSubTypes.h"
#include "lmsckf_msgs/msg/ComponentStatusPubSubTypes.h"
#include "lmsckf_msgs/msg/FrameAckPubSubTypes.h"
#include "lmsckf_msgs/msg/GyroBiasPubSubTypes.h"
#include "lmsckf_msgs/msg/ImuNoisePubSubTypes.h"
#include "lmsckf_msgs/msg/TrackedFeaturesPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "sensor_msgs/msg/CameraInfoPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/ImuPubSubTypes.h"
#include "std_msgs/msg/HeaderPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"

namespace lmsckf::dds {

template <typename Msg>
struct MsgTraits;

#define LMSCKF_DDS_MESSAGE(NS, NAME)         \
  template <>                                \
  struct MsgTraits<NS::NAME> {               \
    using PubSubType = NS::NAME##PubSubType; \
  };

LMSCKF_DDS_MESSAGE(sensor_msgs::msg, Image)
LMSCKF_DDS_MESSAGE(sensor_msgs::msg, Imu)
LMSCKF_DDS_MESSAGE(nav_msgs::msg, Odometry)
LMSCKF_DDS_MESSAGE(lmsckf_msgs::msg, TrackedFeatures)
LMSCKF_DDS_MESSAGE(lmsckf_msgs::msg, GyroBias)
LMSCKF_DDS_MESSAGE(lmsckf_msgs::msg, ComponentStatus)
LMSCKF_DDS_MESSAGE(lmsckf_msgs::msg, FrameAck)
LMSCKF_DDS_MESSAGE(sensor_msgs::msg, CameraInfo)
LMSCKF_DDS_MESSAGE(tf2_msgs::msg, TFMessage)
LMSCKF_DDS_MESSAGE(lmsckf_msgs::msg, ImuNoise)

#undef LMSCKF_DDS_MESSAGE

}  // namespace lmsckf::dds
