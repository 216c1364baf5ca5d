// IDL <-> core conversions: exact round trips and rejection of bad messages.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "common/error.h"
#include "dds/conversions.h"

namespace lmsckf::dds {
namespace {

TEST(Conversions, TimeRoundTripIncludingNegativeStamps) {
  for (int64_t t : {int64_t{0}, int64_t{1403715273262142976}, int64_t{-1}, int64_t{-1500000000}, int64_t{999999999}}) {
    const auto m = toTimeMsg(t);
    EXPECT_LT(m.nanosec(), 1000000000u);
    EXPECT_EQ(fromTimeMsg(m), t) << t;
  }
  const auto m = toTimeMsg(1403715273262142976);
  EXPECT_EQ(m.sec(), 1403715273);
  EXPECT_EQ(m.nanosec(), 262142976u);
  const auto neg = toTimeMsg(-1);
  EXPECT_EQ(neg.sec(), -1);
  EXPECT_EQ(neg.nanosec(), 999999999u);
}

TEST(Conversions, TimeOutOfRangeAndBadNanosecAreRejected) {
  EXPECT_THROW(toTimeMsg(int64_t{3000000000} * kSToNs), InputError);
  builtin_interfaces::msg::Time t;
  t.nanosec(1000000000u);
  EXPECT_THROW(fromTimeMsg(t, "rt/x"), InputError);
}

cv::Mat pattern(int rows, int cols) {
  cv::Mat m(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m.at<uint8_t>(r, c) = static_cast<uint8_t>((r * 31 + c * 7) & 0xff);
  return m;
}

TEST(Conversions, ImageRoundTripIsByteExactAndHandlesRois) {
  const cv::Mat big = pattern(48, 64);
  const cv::Mat roi = big(cv::Rect(3, 5, 40, 30));  // not continuous
  ASSERT_FALSE(roi.isContinuous());
  const auto msg = toImageMsg(roi, 42, "cam0");
  EXPECT_EQ(msg.width(), 40u);
  EXPECT_EQ(msg.height(), 30u);
  EXPECT_EQ(msg.step(), 40u);
  EXPECT_EQ(msg.encoding(), "mono8");
  EXPECT_EQ(msg.header().frame_id(), "cam0");
  EXPECT_EQ(msg.data().size(), 1200u);
  const cv::Mat back = fromImageMsg(msg, "rt/cam0/image_raw");
  ASSERT_EQ(back.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(back, roi, cv::NORM_INF), 0.0);
}

TEST(Conversions, ImageWithPaddedStepIsUnpadded) {
  sensor_msgs::msg::Image m;
  m.encoding("mono8");
  m.width(3);
  m.height(2);
  m.step(4);
  m.data({1, 2, 3, 99, 4, 5, 6, 99});
  const cv::Mat img = fromImageMsg(m, "t");
  EXPECT_EQ(img.at<uint8_t>(0, 2), 3);
  EXPECT_EQ(img.at<uint8_t>(1, 0), 4);
  EXPECT_EQ(img.at<uint8_t>(1, 2), 6);
}

TEST(Conversions, BadImagesAreRejectedWithTheTopicInTheMessage) {
  const auto good = toImageMsg(pattern(4, 5), 0, "cam0");
  auto m = good;
  m.encoding("rgb8");
  try {
    fromImageMsg(m, "rt/cam0/image_raw");
    FAIL() << "rgb8 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rt/cam0/image_raw"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("rgb8"), std::string::npos);
    EXPECT_EQ(e.fault(), InputFault::kWrongFormat);  // the input policy drops and counts it as such
  }
  m = good;
  m.step(4);  // < width
  EXPECT_THROW(fromImageMsg(m, "t"), InputError);
  m = good;
  m.data().pop_back();  // length mismatch
  EXPECT_THROW(fromImageMsg(m, "t"), InputError);
  m = good;
  m.width(0);
  EXPECT_THROW(fromImageMsg(m, "t"), InputError);
  m = good;
  m.is_bigendian(7);
  EXPECT_THROW(fromImageMsg(m, "t"), InputError);
  EXPECT_THROW(toImageMsg(cv::Mat(), 0, "cam0"), InputError);
  EXPECT_THROW(toImageMsg(cv::Mat(2, 2, CV_16UC1, cv::Scalar(0)), 0, "cam0"), InputError);
}

TEST(Conversions, ImuRoundTripAndNanRejection) {
  ImuSample s;
  s.t_ns = 1403715273262142976;
  s.gyro_radps = Eigen::Vector3d(-0.002, 0.0209, 0.0781);
  s.acc_mps2 = Eigen::Vector3d(9.1, 0.01, -3.3);
  const auto m = toImuMsg(s, "imu0");
  EXPECT_EQ(m.orientation_covariance()[0], -1.0);  // ROS: no orientation
  const ImuSample b = fromImuMsg(m, "rt/imu0");
  EXPECT_EQ(b.t_ns, s.t_ns);
  EXPECT_EQ(b.gyro_radps, s.gyro_radps);
  EXPECT_EQ(b.acc_mps2, s.acc_mps2);
  auto bad = m;
  bad.angular_velocity().y(std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(fromImuMsg(bad, "rt/imu0"), InputError);
  bad = m;
  bad.linear_acceleration().z(std::numeric_limits<double>::infinity());
  try {
    fromImuMsg(bad, "rt/imu0 stamp 1.000000000");
    FAIL() << "Inf accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.fault(), InputFault::kNonFinite);
    EXPECT_EQ(std::string(e.what()), "rt/imu0 stamp 1.000000000: linear_acceleration is not finite");
  }
}

TEST(Conversions, FeaturesRoundTripExactly) {
  FeatureFrame f;
  f.t_ns = 123456789012;
  for (int i = 0; i < 3; ++i) {
    FeatureObservation o;
    o.id = 1000 + static_cast<uint64_t>(i);
    o.age = static_cast<uint32_t>(i + 1);
    o.xy0_norm = Eigen::Vector2d(0.1 * i, -0.2);
    o.uv0_px = Eigen::Vector2d(300.25 + i, 200.5);
    o.has_cam1 = (i != 1);
    if (o.has_cam1) {
      o.xy1_norm = Eigen::Vector2d(0.05 * i, -0.21);
      o.uv1_px = Eigen::Vector2d(280.125, 200.75);
    }
    f.features.push_back(o);
  }
  const FeatureFrame b = fromFeaturesMsg(toFeaturesMsg(f, "cam0"), "rt/lmsckf/features");
  EXPECT_EQ(b.t_ns, f.t_ns);
  ASSERT_EQ(b.features.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(b.features[i].id, f.features[i].id);
    EXPECT_EQ(b.features[i].age, f.features[i].age);
    EXPECT_EQ(b.features[i].has_cam1, f.features[i].has_cam1);
    EXPECT_EQ(b.features[i].xy0_norm, f.features[i].xy0_norm);
    EXPECT_EQ(b.features[i].uv0_px, f.features[i].uv0_px);
    EXPECT_EQ(b.features[i].xy1_norm, f.features[i].xy1_norm);
    EXPECT_EQ(b.features[i].uv1_px, f.features[i].uv1_px);
  }
  auto dup = toFeaturesMsg(f, "cam0");
  dup.features()[2].id(dup.features()[0].id());
  EXPECT_THROW(fromFeaturesMsg(dup, "t"), InputError);
  auto nan = toFeaturesMsg(f, "cam0");
  nan.features()[1].u0_px(std::nan(""));
  EXPECT_THROW(fromFeaturesMsg(nan, "t"), InputError);
}

TEST(Conversions, GyroBiasRoundTrip) {
  GyroBiasEstimate g;
  g.t_ns = 77;
  g.bias_radps = Eigen::Vector3d(-0.00225, 0.02154, 0.07703);
  g.covariance_radps2 << 1e-6, 2e-8, 3e-8, 2e-8, 4e-6, 5e-8, 3e-8, 5e-8, 9e-6;
  g.valid = true;
  const GyroBiasEstimate b = fromGyroBiasMsg(toGyroBiasMsg(g, "imu0"), "t");
  EXPECT_EQ(b.t_ns, 77);
  EXPECT_EQ(b.bias_radps, g.bias_radps);
  EXPECT_EQ(b.covariance_radps2, g.covariance_radps2);
  EXPECT_TRUE(b.valid);
  auto bad = toGyroBiasMsg(g, "imu0");
  bad.covariance()[4] = std::nan("");
  EXPECT_THROW(fromGyroBiasMsg(bad, "t"), InputError);
}

TEST(Conversions, OdometryUsesRosLayout) {
  OdometryEstimate o;
  o.t_ns = 1403715273262142976;
  o.p_W_B = Eigen::Vector3d(1.0, -2.0, 0.5);
  o.q_W_B_hamilton = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  o.v_B_mps = Eigen::Vector3d(0.1, 0.2, 0.3);
  o.w_B_radps = Eigen::Vector3d(0.01, 0.02, 0.03);
  o.pose_covariance.setZero();
  o.pose_covariance(0, 1) = 7.0;  // row 0, column 1 -> index 1 (row-major)
  const auto m = toOdometryMsg(o, "world", "imu");
  EXPECT_EQ(m.header().frame_id(), "world");
  EXPECT_EQ(m.child_frame_id(), "imu");
  EXPECT_EQ(m.pose().pose().orientation().w(), o.q_W_B_hamilton.w());
  EXPECT_EQ(m.pose().pose().orientation().z(), o.q_W_B_hamilton.z());
  EXPECT_EQ(m.pose().covariance()[1], 7.0);
  EXPECT_EQ(m.pose().covariance()[6], 0.0);
  const OdometryEstimate b = fromOdometryMsg(m, "t");
  EXPECT_EQ(b.t_ns, o.t_ns);
  EXPECT_EQ(b.p_W_B, o.p_W_B);
  EXPECT_EQ(b.q_W_B_hamilton.coeffs(), o.q_W_B_hamilton.coeffs());
  EXPECT_EQ(b.v_B_mps, o.v_B_mps);
  EXPECT_EQ(b.w_B_radps, o.w_B_radps);
  EXPECT_EQ(b.pose_covariance, o.pose_covariance);
  auto bad = m;
  bad.pose().pose().orientation(geometry_msgs::msg::Quaternion());  // all zero
  EXPECT_THROW(fromOdometryMsg(bad, "t"), InputError);
}

}  // namespace
}  // namespace lmsckf::dds
