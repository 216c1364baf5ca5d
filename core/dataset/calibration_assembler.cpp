#include "dataset/calibration_assembler.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/error.h"

namespace lmsckf {

std::vector<FrameTransform> calibrationTransforms(const StereoCalibration& c) {
  const Eigen::Isometry3d T_I_B = c.imu.T_B_I.inverse();
  return {{frame::kBody, frame::kImu, c.imu.T_B_I},
          {frame::kImu, frame::kCam0, T_I_B * c.cam0.T_B_C},
          {frame::kImu, frame::kCam1, T_I_B * c.cam1.T_B_C}};
}

void CalibrationAssembler::setCameraInfo(int cam, const CameraInfo& info, const std::string& source) {
  if (cam != 0 && cam != 1) throw std::invalid_argument("CalibrationAssembler: cam must be 0 or 1");
  CameraModel m = cameraModelFromInfo(info, source);
  const auto& other = cam_[1 - cam];
  if (other && (other->width() != m.width() || other->height() != m.height()))
    throw InputError(source,
                     "size " + std::to_string(m.width()) + "x" + std::to_string(m.height()) + " differs from cam" +
                         std::to_string(1 - cam) + "'s " + std::to_string(other->width()) + "x" +
                         std::to_string(other->height()),
                     InputFault::kWrongFormat);
  cam_[cam] = std::move(m);
}

bool CalibrationAssembler::setTransform(const FrameTransform& t) {
  auto match = [&](const std::string& parent, const std::string& child, bool& inverted) {
    inverted = t.parent == child && t.child == parent;
    return (t.parent == parent && t.child == child) || inverted;
  };
  bool inv = false;
  for (int cam = 0; cam < 2; ++cam) {
    if (match(frame::kImu, cam == 0 ? frame::kCam0 : frame::kCam1, inv)) {
      T_I_C_[cam] = inv ? t.T_parent_child.inverse() : t.T_parent_child;
      return true;
    }
  }
  if (match(frame::kBody, frame::kImu, inv)) {
    T_B_I_ = inv ? t.T_parent_child.inverse() : t.T_parent_child;
    return true;
  }
  return false;
}

void CalibrationAssembler::setImuNoise(const ImuCalibration& noise) {
  imu_ = noise;
  imu_->T_B_I = Eigen::Isometry3d::Identity();
}

std::string CalibrationAssembler::missing() const {
  std::vector<std::string> m;
  if (!cam_[0]) m.push_back("cam0 camera_info");
  if (!cam_[1]) m.push_back("cam1 camera_info");
  if (!T_I_C_[0]) m.push_back("tf " + frame::kImu + "->" + frame::kCam0);
  if (!T_I_C_[1]) m.push_back("tf " + frame::kImu + "->" + frame::kCam1);
  if (!imu_) m.push_back("imu noise");
  std::string out;
  for (const auto& s : m) out += (out.empty() ? "" : ", ") + s;
  return out;
}

StereoCalibration CalibrationAssembler::calibration() const {
  if (!complete()) throw std::logic_error("CalibrationAssembler: incomplete (" + missing() + ")");
  StereoCalibration c;
  c.imu = *imu_;
  c.imu.T_B_I = T_B_I_;
  for (int cam = 0; cam < 2; ++cam) {
    CameraCalibration& cc = cam == 0 ? c.cam0 : c.cam1;
    cc.name = cam == 0 ? frame::kCam0 : frame::kCam1;
    cc.model = *cam_[cam];
    cc.T_B_C = T_B_I_ * *T_I_C_[cam];
  }
  return c;
}

namespace {

bool close(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

std::string num(double x) {
  std::ostringstream os;
  os.precision(12);
  os << x;
  return os.str();
}

std::string transformDifference(const std::string& what, const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double dR = (a.linear() - b.linear()).cwiseAbs().maxCoeff();
  const double dt = (a.translation() - b.translation()).cwiseAbs().maxCoeff();
  if (dR <= 1e-9 && dt <= 1e-9) return "";
  return what + " differs (rotation entries by " + num(dR) + ", translation by " + num(dt) + " m)";
}

std::string cameraDifference(const std::string& name, const CameraModel& a, const CameraModel& b) {
  if (a.width() != b.width() || a.height() != b.height())
    return name + " size " + std::to_string(a.width()) + "x" + std::to_string(a.height()) + " -> " +
           std::to_string(b.width()) + "x" + std::to_string(b.height());
  if (a.distortionModel() != b.distortionModel())
    return name + " distortion model " + toString(a.distortionModel()) + " -> " + toString(b.distortionModel());
  const char* k_names[] = {"fu", "fv", "cu", "cv"};
  for (int i = 0; i < 4; ++i)
    if (!close(a.intrinsics()(i), b.intrinsics()(i), 1e-9))
      return name + " " + k_names[i] + " " + num(a.intrinsics()(i)) + " -> " + num(b.intrinsics()(i));
  for (int i = 0; i < 4; ++i)
    if (!close(a.distortion()(i), b.distortion()(i), 1e-9))
      return name + " distortion[" + std::to_string(i) + "] " + num(a.distortion()(i)) + " -> " +
             num(b.distortion()(i));
  return "";
}

}  // namespace

std::string calibrationDifference(const StereoCalibration& a, const StereoCalibration& b) {
  std::string d;
  if (!(d = cameraDifference("cam0", a.cam0.model, b.cam0.model)).empty()) return d;
  if (!(d = cameraDifference("cam1", a.cam1.model, b.cam1.model)).empty()) return d;
  if (!(d = transformDifference("T_cam0_imu", a.T_C0_I(), b.T_C0_I())).empty()) return d;
  if (!(d = transformDifference("T_cam1_imu", a.T_C1_I(), b.T_C1_I())).empty()) return d;
  if (!(d = transformDifference("T_body_imu", a.imu.T_B_I, b.imu.T_B_I)).empty()) return d;
  const std::pair<const char*, double ImuCalibration::*> imu_fields[] = {
      {"imu rate_hz", &ImuCalibration::rate_hz},
      {"imu gyroscope_noise_density", &ImuCalibration::gyro_noise_density},
      {"imu gyroscope_random_walk", &ImuCalibration::gyro_random_walk},
      {"imu accelerometer_noise_density", &ImuCalibration::acc_noise_density},
      {"imu accelerometer_random_walk", &ImuCalibration::acc_random_walk}};
  for (const auto& [name, field] : imu_fields)
    if (!close(a.imu.*field, b.imu.*field, 1e-9))
      return std::string(name) + " " + num(a.imu.*field) + " -> " + num(b.imu.*field);
  return "";
}

}  // namespace lmsckf
