#include "dds/conversions.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_set>

#include "common/error.h"

namespace lmsckf::dds {

namespace {

bool finite3(double a, double b, double c) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

geometry_msgs::msg::Vector3 vec3(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

Eigen::Vector3d vec3(const geometry_msgs::msg::Vector3& m, const std::string& source, const char* field) {
  if (!finite3(m.x(), m.y(), m.z()))
    throw InputError(source, std::string(field) + " is not finite", InputFault::kNonFinite);
  return Eigen::Vector3d(m.x(), m.y(), m.z());
}

}  // namespace

std_msgs::msg::Header toHeaderMsg(int64_t t_ns, const std::string& frame_id) {
  std_msgs::msg::Header h;
  h.stamp(toTimeMsg(t_ns));
  h.frame_id(frame_id);
  return h;
}

builtin_interfaces::msg::Time toTimeMsg(int64_t t_ns) {
  // Floor division so that nanosec stays in [0, 1e9) for negative stamps.
  int64_t sec = t_ns / kSToNs;
  int64_t nsec = t_ns % kSToNs;
  if (nsec < 0) {
    nsec += kSToNs;
    --sec;
  }
  if (sec < std::numeric_limits<int32_t>::min() || sec > std::numeric_limits<int32_t>::max())
    throw InputError("time", "stamp " + std::to_string(t_ns) + " ns does not fit ROS Time (int32 seconds)");
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<int32_t>(sec));
  t.nanosec(static_cast<uint32_t>(nsec));
  return t;
}

int64_t fromTimeMsg(const builtin_interfaces::msg::Time& t, const std::string& source) {
  if (t.nanosec() >= 1000000000u)
    throw InputError(source, "header.stamp.nanosec " + std::to_string(t.nanosec()) + " >= 1e9", InputFault::kMalformed);
  return static_cast<int64_t>(t.sec()) * kSToNs + static_cast<int64_t>(t.nanosec());
}

void toImageMsg(const cv::Mat& img, int64_t t_ns, const std::string& frame_id, sensor_msgs::msg::Image& out) {
  if (img.empty()) throw InputError("image " + frame_id, "empty image");
  if (img.type() != CV_8UC1) throw InputError("image " + frame_id, "only mono8 (CV_8UC1) images are supported");
  out.header(toHeaderMsg(t_ns, frame_id));
  out.height(static_cast<uint32_t>(img.rows));
  out.width(static_cast<uint32_t>(img.cols));
  out.encoding(kMono8);
  out.is_bigendian(0);
  out.step(static_cast<uint32_t>(img.cols));
  std::vector<uint8_t>& data = out.data();
  data.resize(static_cast<size_t>(img.rows) * static_cast<size_t>(img.cols));
  if (img.isContinuous()) {
    std::memcpy(data.data(), img.data, data.size());
  } else {
    for (int r = 0; r < img.rows; ++r)
      std::memcpy(data.data() + static_cast<size_t>(r) * img.cols, img.ptr<uint8_t>(r), img.cols);
  }
}

sensor_msgs::msg::Image toImageMsg(const cv::Mat& mono8, int64_t t_ns, const std::string& frame_id) {
  sensor_msgs::msg::Image m;
  toImageMsg(mono8, t_ns, frame_id, m);
  return m;
}

sensor_msgs::msg::Image emptyImageMsg(int64_t t_ns, const std::string& frame_id) {
  sensor_msgs::msg::Image m;
  m.header(toHeaderMsg(t_ns, frame_id));
  m.encoding(kMono8);
  return m;
}

cv::Mat fromImageMsg(const sensor_msgs::msg::Image& msg, const std::string& source, bool allow_empty) {
  if (allow_empty && msg.width() == 0 && msg.height() == 0 && msg.step() == 0 && msg.data().empty()) return cv::Mat();
  if (msg.encoding() != kMono8)
    throw InputError(source, "image encoding '" + msg.encoding() + "' is not supported (only mono8 for now)",
                     InputFault::kWrongFormat);
  if (msg.width() == 0 || msg.height() == 0)
    throw InputError(source, "image size " + std::to_string(msg.width()) + "x" + std::to_string(msg.height()),
                     InputFault::kWrongFormat);
  if (msg.width() > 1u << 15 || msg.height() > 1u << 15)
    throw InputError(
        source,
        "image size " + std::to_string(msg.width()) + "x" + std::to_string(msg.height()) + " is implausibly large",
        InputFault::kWrongFormat);
  if (msg.is_bigendian() > 1) throw InputError(source, "is_bigendian must be 0 or 1", InputFault::kWrongFormat);
  if (msg.step() < msg.width())
    throw InputError(source,
                     "step " + std::to_string(msg.step()) + " < width " + std::to_string(msg.width()) + " for mono8",
                     InputFault::kWrongFormat);
  const size_t expected = static_cast<size_t>(msg.step()) * msg.height();
  if (msg.data().size() != expected)
    throw InputError(
        source, "data has " + std::to_string(msg.data().size()) + " bytes, step*height = " + std::to_string(expected),
        InputFault::kWrongFormat);
  cv::Mat out(static_cast<int>(msg.height()), static_cast<int>(msg.width()), CV_8UC1);
  for (int r = 0; r < out.rows; ++r)
    std::memcpy(out.ptr<uint8_t>(r), msg.data().data() + static_cast<size_t>(r) * msg.step(), msg.width());
  return out;
}

sensor_msgs::msg::Imu toImuMsg(const ImuSample& s, const std::string& frame_id) {
  sensor_msgs::msg::Imu m;
  m.header(toHeaderMsg(s.t_ns, frame_id));
  geometry_msgs::msg::Quaternion q;
  q.x(0.0);
  q.y(0.0);
  q.z(0.0);
  q.w(1.0);
  m.orientation(q);
  std::array<double, 9> none{};
  none[0] = -1.0;  // ROS: orientation not provided
  m.orientation_covariance(none);
  m.angular_velocity(vec3(s.gyro_radps));
  m.angular_velocity_covariance(std::array<double, 9>{});
  m.linear_acceleration(vec3(s.acc_mps2));
  m.linear_acceleration_covariance(std::array<double, 9>{});
  return m;
}

ImuSample fromImuMsg(const sensor_msgs::msg::Imu& msg, const std::string& source) {
  ImuSample s;
  s.t_ns = fromTimeMsg(msg.header().stamp(), source);
  s.gyro_radps = vec3(msg.angular_velocity(), source, "angular_velocity");
  s.acc_mps2 = vec3(msg.linear_acceleration(), source, "linear_acceleration");
  return s;
}

lmsckf_msgs::msg::TrackedFeatures toFeaturesMsg(const FeatureFrame& f, const std::string& frame_id) {
  lmsckf_msgs::msg::TrackedFeatures m;
  m.header(toHeaderMsg(f.t_ns, frame_id));
  m.features().resize(f.features.size());
  for (size_t i = 0; i < f.features.size(); ++i) {
    const FeatureObservation& o = f.features[i];
    lmsckf_msgs::msg::TrackedFeature& t = m.features()[i];
    t.id(o.id);
    t.age(o.age);
    t.x0_norm(o.xy0_norm.x());
    t.y0_norm(o.xy0_norm.y());
    t.u0_px(o.uv0_px.x());
    t.v0_px(o.uv0_px.y());
    t.has_cam1(o.has_cam1);
    t.x1_norm(o.xy1_norm.x());
    t.y1_norm(o.xy1_norm.y());
    t.u1_px(o.uv1_px.x());
    t.v1_px(o.uv1_px.y());
  }
  return m;
}

FeatureFrame fromFeaturesMsg(const lmsckf_msgs::msg::TrackedFeatures& msg, const std::string& source) {
  FeatureFrame f;
  f.t_ns = fromTimeMsg(msg.header().stamp(), source);
  f.features.resize(msg.features().size());
  std::unordered_set<uint64_t> ids;
  ids.reserve(msg.features().size());
  for (size_t i = 0; i < msg.features().size(); ++i) {
    const lmsckf_msgs::msg::TrackedFeature& t = msg.features()[i];
    const double v[8] = {t.x0_norm(), t.y0_norm(), t.u0_px(), t.v0_px(),
                         t.x1_norm(), t.y1_norm(), t.u1_px(), t.v1_px()};
    for (double x : v)
      if (!std::isfinite(x))
        throw InputError(source, "feature " + std::to_string(t.id()) + " has a non-finite coordinate",
                         InputFault::kNonFinite);
    if (!ids.insert(t.id()).second)
      throw InputError(source, "duplicate feature id " + std::to_string(t.id()), InputFault::kMalformed);
    FeatureObservation& o = f.features[i];
    o.id = t.id();
    o.age = t.age();
    o.xy0_norm = Eigen::Vector2d(t.x0_norm(), t.y0_norm());
    o.uv0_px = Eigen::Vector2d(t.u0_px(), t.v0_px());
    o.has_cam1 = t.has_cam1();
    o.xy1_norm = Eigen::Vector2d(t.x1_norm(), t.y1_norm());
    o.uv1_px = Eigen::Vector2d(t.u1_px(), t.v1_px());
  }
  return f;
}

lmsckf_msgs::msg::GyroBias toGyroBiasMsg(const GyroBiasEstimate& b, const std::string& frame_id) {
  lmsckf_msgs::msg::GyroBias m;
  m.header(toHeaderMsg(b.t_ns, frame_id));
  m.bias(vec3(b.bias_radps));
  std::array<double, 9> c{};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c[static_cast<size_t>(3 * r + k)] = b.covariance_radps2(r, k);
  m.covariance(c);
  m.valid(b.valid);
  return m;
}

GyroBiasEstimate fromGyroBiasMsg(const lmsckf_msgs::msg::GyroBias& msg, const std::string& source) {
  GyroBiasEstimate b;
  b.t_ns = fromTimeMsg(msg.header().stamp(), source);
  b.bias_radps = vec3(msg.bias(), source, "bias");
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      const double v = msg.covariance()[static_cast<size_t>(3 * r + k)];
      if (!std::isfinite(v)) throw InputError(source, "covariance is not finite", InputFault::kNonFinite);
      b.covariance_radps2(r, k) = v;
    }
  b.valid = msg.valid();
  return b;
}

nav_msgs::msg::Odometry toOdometryMsg(const OdometryEstimate& o, const std::string& world_frame,
                                      const std::string& body_frame) {
  nav_msgs::msg::Odometry m;
  m.header(toHeaderMsg(o.t_ns, world_frame));
  m.child_frame_id(body_frame);
  geometry_msgs::msg::Point p;
  p.x(o.p_W_B.x());
  p.y(o.p_W_B.y());
  p.z(o.p_W_B.z());
  geometry_msgs::msg::Quaternion q;
  q.x(o.q_W_B_hamilton.x());
  q.y(o.q_W_B_hamilton.y());
  q.z(o.q_W_B_hamilton.z());
  q.w(o.q_W_B_hamilton.w());
  m.pose().pose().position(p);
  m.pose().pose().orientation(q);
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 6; ++k) {
      m.pose().covariance()[static_cast<size_t>(6 * r + k)] = o.pose_covariance(r, k);
      m.twist().covariance()[static_cast<size_t>(6 * r + k)] = o.twist_covariance(r, k);
    }
  m.twist().twist().linear(vec3(o.v_B_mps));
  m.twist().twist().angular(vec3(o.w_B_radps));
  return m;
}

OdometryEstimate fromOdometryMsg(const nav_msgs::msg::Odometry& msg, const std::string& source) {
  OdometryEstimate o;
  o.t_ns = fromTimeMsg(msg.header().stamp(), source);
  const auto& p = msg.pose().pose().position();
  const auto& q = msg.pose().pose().orientation();
  if (!finite3(p.x(), p.y(), p.z())) throw InputError(source, "pose.position is not finite");
  if (!finite3(q.x(), q.y(), q.z()) || !std::isfinite(q.w()))
    throw InputError(source, "pose.orientation is not finite");
  o.p_W_B = Eigen::Vector3d(p.x(), p.y(), p.z());
  o.q_W_B_hamilton = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  if (o.q_W_B_hamilton.norm() < 1e-9) throw InputError(source, "pose.orientation is a zero quaternion");
  o.v_B_mps = vec3(msg.twist().twist().linear(), source, "twist.linear");
  o.w_B_radps = vec3(msg.twist().twist().angular(), source, "twist.angular");
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 6; ++k) {
      o.pose_covariance(r, k) = msg.pose().covariance()[static_cast<size_t>(6 * r + k)];
      o.twist_covariance(r, k) = msg.twist().covariance()[static_cast<size_t>(6 * r + k)];
    }
  return o;
}

}  // namespace lmsckf::dds
