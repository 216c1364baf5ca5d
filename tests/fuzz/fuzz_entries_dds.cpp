// The DDS message -> core conversions (components/dds/conversions.h), fed
// the way a DataReader feeds them: a CDR payload deserialized by the type's
// PubSubType (fastddsgen's code, compiled in this tree), then converted.
#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cstring>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "common/error.h"
#include "dds/conversions.h"
#include "dds/messages.h"
#include "fuzz_entries.h"

namespace lmsckf::fuzz {
namespace {

/// Deserializes `data` into `msg` as Fast DDS does on receipt; false when the
/// payload does not decode (Fast DDS drops such a sample).
template <typename Msg>
bool decode(const uint8_t* data, size_t size, Msg& msg) {
  if (size > (1u << 24)) return false;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  typename dds::MsgTraits<Msg>::PubSubType type;
  return type.deserialize(&payload, &msg);
}

void require(bool ok, const char* what) {
  if (!ok) throw std::logic_error(std::string("round trip changed the ") + what);
}

}  // namespace

bool ddsImage(const uint8_t* data, size_t size) {
  sensor_msgs::msg::Image msg;
  if (!decode(data, size, msg)) return false;
  return accepted([&] {
    const int64_t t_ns = dds::fromTimeMsg(msg.header().stamp(), "fuzz/image");
    const cv::Mat img = dds::fromImageMsg(msg, "fuzz/image", /*allow_empty=*/true);
    if (img.empty()) return;
    const cv::Mat back = dds::fromImageMsg(dds::toImageMsg(img, t_ns, "cam0"), "fuzz/image");
    require(back.size() == img.size() && cv::countNonZero(back != img) == 0, "image");
  });
}

bool ddsImu(const uint8_t* data, size_t size) {
  sensor_msgs::msg::Imu msg;
  if (!decode(data, size, msg)) return false;
  return accepted([&] {
    const ImuSample s = dds::fromImuMsg(msg, "fuzz/imu");
    const ImuSample back = dds::fromImuMsg(dds::toImuMsg(s, "imu0"), "fuzz/imu");
    require(back.t_ns == s.t_ns && back.gyro_radps == s.gyro_radps && back.acc_mps2 == s.acc_mps2, "IMU sample");
  });
}

bool ddsFeatures(const uint8_t* data, size_t size) {
  lmsckf_msgs::msg::TrackedFeatures msg;
  if (!decode(data, size, msg)) return false;
  return accepted([&] {
    const FeatureFrame f = dds::fromFeaturesMsg(msg, "fuzz/features");
    const FeatureFrame back = dds::fromFeaturesMsg(dds::toFeaturesMsg(f, "cam0"), "fuzz/features");
    require(back.t_ns == f.t_ns && back.features.size() == f.features.size(), "feature frame");
    for (size_t i = 0; i < f.features.size(); ++i) {
      const FeatureObservation& a = f.features[i];
      const FeatureObservation& b = back.features[i];
      require(a.id == b.id && a.age == b.age && a.has_cam1 == b.has_cam1 && a.xy0_norm == b.xy0_norm &&
                  a.uv0_px == b.uv0_px && a.xy1_norm == b.xy1_norm && a.uv1_px == b.uv1_px,
              "feature");
    }
  });
}

bool ddsGyroBias(const uint8_t* data, size_t size) {
  lmsckf_msgs::msg::GyroBias msg;
  if (!decode(data, size, msg)) return false;
  return accepted([&] {
    const GyroBiasEstimate b = dds::fromGyroBiasMsg(msg, "fuzz/gyro_bias");
    const GyroBiasEstimate back = dds::fromGyroBiasMsg(dds::toGyroBiasMsg(b, "imu0"), "fuzz/gyro_bias");
    require(back.t_ns == b.t_ns && back.bias_radps == b.bias_radps && back.covariance_radps2 == b.covariance_radps2 &&
                back.valid == b.valid,
            "gyro bias");
  });
}

bool ddsOdometry(const uint8_t* data, size_t size) {
  nav_msgs::msg::Odometry msg;
  if (!decode(data, size, msg)) return false;
  return accepted([&] {
    const OdometryEstimate o = dds::fromOdometryMsg(msg, "fuzz/odometry");
    const OdometryEstimate back = dds::fromOdometryMsg(dds::toOdometryMsg(o, "world", "body"), "fuzz/odometry");
    require(back.t_ns == o.t_ns && back.p_W_B == o.p_W_B && back.q_W_B_hamilton.coeffs() == o.q_W_B_hamilton.coeffs(),
            "odometry");
  });
}

}  // namespace lmsckf::fuzz
