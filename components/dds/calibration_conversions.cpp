#include "dds/calibration_conversions.h"

#include <cmath>

#include "common/error.h"
#include "dds/conversions.h"

namespace lmsckf::dds {

sensor_msgs::msg::CameraInfo toCameraInfoMsg(const CameraInfo& c, int64_t t_ns) {
  sensor_msgs::msg::CameraInfo m;
  m.header(toHeaderMsg(t_ns, c.frame_id));
  m.height(c.height);
  m.width(c.width);
  m.distortion_model(c.distortion_model);
  m.d(c.d);
  m.k(c.k);
  m.r(c.r);
  m.p(c.p);
  m.binning_x(0);
  m.binning_y(0);
  return m;  // roi all zero = the full image (ROS convention)
}

CameraInfo fromCameraInfoMsg(const sensor_msgs::msg::CameraInfo& m) {
  CameraInfo c;
  c.frame_id = m.header().frame_id();
  c.height = m.height();
  c.width = m.width();
  c.distortion_model = m.distortion_model();
  c.d = m.d();
  c.k = m.k();
  c.r = m.r();
  c.p = m.p();
  return c;
}

tf2_msgs::msg::TFMessage toTfMessage(const std::vector<FrameTransform>& transforms, int64_t t_ns) {
  tf2_msgs::msg::TFMessage msg;
  for (const FrameTransform& t : transforms) {
    geometry_msgs::msg::TransformStamped ts;
    ts.header(toHeaderMsg(t_ns, t.parent));
    ts.child_frame_id(t.child);
    const Eigen::Vector3d p = t.T_parent_child.translation();
    const Eigen::Quaterniond q_hamilton(t.T_parent_child.linear());
    geometry_msgs::msg::Transform tf;
    tf.translation().x(p.x());
    tf.translation().y(p.y());
    tf.translation().z(p.z());
    tf.rotation().x(q_hamilton.x());
    tf.rotation().y(q_hamilton.y());
    tf.rotation().z(q_hamilton.z());
    tf.rotation().w(q_hamilton.w());
    ts.transform(tf);
    msg.transforms().push_back(ts);
  }
  return msg;
}

std::vector<FrameTransform> fromTfMessage(const tf2_msgs::msg::TFMessage& msg, const std::string& source) {
  std::vector<FrameTransform> out;
  for (const auto& ts : msg.transforms()) {
    const std::string name = source + " (" + ts.header().frame_id() + " -> " + ts.child_frame_id() + ")";
    const auto& tr = ts.transform().translation();
    const auto& r = ts.transform().rotation();
    const Eigen::Vector3d p(tr.x(), tr.y(), tr.z());
    Eigen::Quaterniond q_hamilton(r.w(), r.x(), r.y(), r.z());
    if (!p.allFinite() || !q_hamilton.coeffs().allFinite())
      throw InputError(name, "non-finite transform", InputFault::kNonFinite);
    if (std::abs(q_hamilton.norm() - 1.0) > 1e-6)
      throw InputError(name, "rotation quaternion norm " + std::to_string(q_hamilton.norm()) + " is not 1",
                       InputFault::kMalformed);
    q_hamilton.normalize();
    FrameTransform t;
    t.parent = ts.header().frame_id();
    t.child = ts.child_frame_id();
    t.T_parent_child.linear() = q_hamilton.toRotationMatrix();
    t.T_parent_child.translation() = p;
    out.push_back(t);
  }
  return out;
}

lmsckf_msgs::msg::ImuNoise toImuNoiseMsg(const ImuCalibration& imu, const std::string& frame_id, int64_t t_ns) {
  lmsckf_msgs::msg::ImuNoise m;
  m.header(toHeaderMsg(t_ns, frame_id));
  m.rate_hz(imu.rate_hz);
  m.gyroscope_noise_density(imu.gyro_noise_density);
  m.gyroscope_random_walk(imu.gyro_random_walk);
  m.accelerometer_noise_density(imu.acc_noise_density);
  m.accelerometer_random_walk(imu.acc_random_walk);
  return m;
}

ImuCalibration fromImuNoiseMsg(const lmsckf_msgs::msg::ImuNoise& m, const std::string& source) {
  ImuCalibration imu;
  const std::pair<const char*, double> fields[] = {{"rate_hz", m.rate_hz()},
                                                   {"gyroscope_noise_density", m.gyroscope_noise_density()},
                                                   {"gyroscope_random_walk", m.gyroscope_random_walk()},
                                                   {"accelerometer_noise_density", m.accelerometer_noise_density()},
                                                   {"accelerometer_random_walk", m.accelerometer_random_walk()}};
  for (const auto& [key, v] : fields)
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(source, std::string(key) + " must be finite and positive", InputFault::kMalformed);
  imu.rate_hz = m.rate_hz();
  imu.gyro_noise_density = m.gyroscope_noise_density();
  imu.gyro_random_walk = m.gyroscope_random_walk();
  imu.acc_noise_density = m.accelerometer_noise_density();
  imu.acc_random_walk = m.accelerometer_random_walk();
  return imu;
}

}  // namespace lmsckf::dds
