#pragma once
// The generated message types and their PubSubTypes, with a trait mapping a
// message to its TypeSupport (used by the Writer/Reader templates).
#include <fastcdr/exceptions/Exception.h>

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

/// A generated PubSubType whose deserialize() rejects every malformed payload
/// instead of throwing. fastddsgen's deserialize() catches only
/// NotEnoughMemoryException; fastcdr's BadParamException (an encapsulation
/// byte that is neither CDR_BE nor CDR_LE, a bool that is not 0 or 1, ...)
/// unwinds through DataReader::take_next_sample() into Fast DDS' listener
/// thread and terminates the process: one malformed packet on a topic would
/// kill the component (found by tests/fuzz, fuzz_dds_*). Returning false makes
/// Fast DDS drop the sample.
template <typename Generated>
class CheckedPubSubType : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

template <typename Msg>
struct MsgTraits;

#define LMSCKF_DDS_MESSAGE(NS, NAME)                            \
  template <>                                                   \
  struct MsgTraits<NS::NAME> {                                  \
    using PubSubType = CheckedPubSubType<NS::NAME##PubSubType>; \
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
