// The calibration messages: EuRoC's calibration through CameraInfo, TFMessage
// and ImuNoise, serialized to CDR and back (the wire form), reassembled.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "common/test_paths.h"
#include "dataset/calibration.h"
#include "dataset/calibration_assembler.h"
#include "dds/calibration_conversions.h"
#include "dds/conversions.h"
#include "dds/messages.h"

namespace lmsckf::dds {
namespace {

/// msg -> CDR bytes -> msg, with the type's own PubSubType.
template <typename Msg>
Msg throughWire(const Msg& msg) {
  typename MsgTraits<Msg>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<Msg*>(&msg))());
  EXPECT_TRUE(type.serialize(const_cast<Msg*>(&msg), &payload));
  Msg out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

double maxDiff(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

TEST(CalibrationMessages, EurocCalibrationRoundTripsThroughCameraInfoAndTfStatic) {
  const StereoCalibration c = loadStereoCalibration(test::testDataDir() + "/euroc_v101_excerpt");
  const int64_t t_ns = 1403715273262142976;
  CalibrationAssembler a;
  for (int cam = 0; cam < 2; ++cam) {
    const CameraModel& m = cam == 0 ? c.cam0.model : c.cam1.model;
    const auto msg = throughWire(toCameraInfoMsg(toCameraInfo(m, cam == 0 ? "cam0" : "cam1"), t_ns));
    EXPECT_EQ(msg.header().frame_id(), cam == 0 ? "cam0" : "cam1");
    EXPECT_EQ(fromTimeMsg(msg.header().stamp()), t_ns);
    EXPECT_EQ(msg.width(), 752u);
    EXPECT_EQ(msg.height(), 480u);
    EXPECT_EQ(msg.distortion_model(), "plumb_bob");
    // K and D exactly as in sensor.yaml.
    EXPECT_EQ(msg.k()[0], m.fu());
    EXPECT_EQ(msg.k()[4], m.fv());
    EXPECT_EQ(msg.k()[2], m.cu());
    EXPECT_EQ(msg.k()[5], m.cv());
    EXPECT_EQ(msg.k()[8], 1.0);
    ASSERT_EQ(msg.d().size(), 5u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(msg.d()[static_cast<size_t>(i)], m.distortion()(i));
    a.setCameraInfo(cam, fromCameraInfoMsg(msg), "cam_info");
  }
  EXPECT_EQ(toCameraInfoMsg(toCameraInfo(c.cam0.model, "cam0"), t_ns).k()[0], 458.654);
  EXPECT_EQ(toCameraInfoMsg(toCameraInfo(c.cam1.model, "cam1"), t_ns).d()[0], -0.28368365);

  const auto tf = throughWire(toTfMessage(calibrationTransforms(c), t_ns));
  ASSERT_EQ(tf.transforms().size(), 3u);
  EXPECT_EQ(tf.transforms()[1].header().frame_id(), "imu0");
  EXPECT_EQ(tf.transforms()[1].child_frame_id(), "cam0");
  EXPECT_EQ(tf.transforms()[2].child_frame_id(), "cam1");
  for (const auto& t : fromTfMessage(tf, "/tf_static")) a.setTransform(t);
  a.setImuNoise(fromImuNoiseMsg(throughWire(toImuNoiseMsg(c.imu, "imu0", t_ns)), "/imu0/noise"));

  ASSERT_TRUE(a.complete()) << a.missing();
  const StereoCalibration got = a.calibration();
  EXPECT_LE(maxDiff(got.T_C0_I(), c.T_C0_I()), 1e-12);
  EXPECT_LE(maxDiff(got.T_C1_I(), c.T_C1_I()), 1e-12);
  EXPECT_LE(maxDiff(got.T_C1_C0(), c.T_C1_C0()), 1e-12);
  EXPECT_EQ(got.cam0.model.intrinsics(), c.cam0.model.intrinsics());
  EXPECT_EQ(got.cam1.model.distortion(), c.cam1.model.distortion());
  EXPECT_EQ(got.imu.gyro_noise_density, 1.6968e-4);
  EXPECT_EQ(got.imu.acc_random_walk, 3.0e-3);
  EXPECT_EQ(got.imu.rate_hz, 200.0);
  EXPECT_EQ(calibrationDifference(c, got), "");
}

TEST(CalibrationMessages, BadTransformsAndNoiseAreRejected) {
  auto tf = toTfMessage(calibrationTransforms(eurocDefaultCalibration()), 0);
  tf.transforms()[0].transform().rotation().w(2.0);
  try {
    fromTfMessage(tf, "/tf_static");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/tf_static (base_link -> imu0)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("norm"), std::string::npos) << e.what();
  }
  tf.transforms()[0].transform().translation().x(std::nan(""));
  EXPECT_THROW(fromTfMessage(tf, "/tf_static"), InputError);
  auto noise = toImuNoiseMsg(ImuCalibration(), "imu0", 0);
  noise.gyroscope_random_walk(0.0);
  try {
    fromImuNoiseMsg(noise, "/imu0/noise");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gyroscope_random_walk"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lmsckf::dds
