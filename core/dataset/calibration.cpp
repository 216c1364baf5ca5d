#include "dataset/calibration.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/error.h"

namespace lmsckf {
namespace {

// EuRoC's sensor.yaml files start with OpenCV's "%YAML:1.0" directive, which
// is not valid YAML 1.2; drop it before handing the text to yaml-cpp.
YAML::Node loadSensorYaml(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot open calibration file");
  std::stringstream text;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first && line.rfind("%YAML", 0) == 0) {
      first = false;
      continue;
    }
    first = false;
    text << line << '\n';
  }
  try {
    YAML::Node n = YAML::Load(text.str());
    if (!n.IsMap()) throw InputError(file, "expected a map of calibration keys");
    return n;
  } catch (const YAML::Exception& e) {
    throw InputError(file, std::string("YAML syntax error: ") + e.what());
  }
}

template <typename T>
T required(const YAML::Node& n, const std::string& key, const std::string& file) {
  // operator[] on a scalar or a sequence throws YAML::BadSubscript: check the kind first.
  if (!n.IsMap()) throw InputError(file, "expected a map holding key '" + key + "'");
  if (!n[key]) throw InputError(file, "missing key '" + key + "'");
  try {
    return n[key].as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(file, "key '" + key + "' has the wrong type");
  }
}

std::vector<double> requiredNumbers(const YAML::Node& n, const std::string& key, size_t count,
                                    const std::string& file) {
  auto v = required<std::vector<double>>(n, key, file);
  if (v.size() != count)
    throw InputError(
        file, "key '" + key + "' must have " + std::to_string(count) + " numbers, has " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x)) throw InputError(file, "key '" + key + "' has a non-finite number");
  return v;
}

Eigen::Isometry3d readTransform(const YAML::Node& n, const std::string& file) {
  if (!n["T_BS"]) throw InputError(file, "missing key 'T_BS'");
  const YAML::Node t = n["T_BS"];
  const auto data = requiredNumbers(t, "data", 16, file + " (T_BS)");
  Eigen::Matrix4d M;
  for (size_t i = 0; i < 16; ++i) M(static_cast<int>(i / 4), static_cast<int>(i % 4)) = data[i];
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0.0)
    throw InputError(file, "T_BS rotation part is not a rotation matrix");
  // Re-orthonormalize: EuRoC prints 12 digits; the filter wants an exact rotation.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * svd.matrixV().transpose();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

std::string resolveMav0(const std::string& dir) {
  namespace fs = std::filesystem;
  if (fs::is_directory(fs::path(dir) / "mav0")) return (fs::path(dir) / "mav0").string();
  if (fs::path(dir).filename() == "mav0" || fs::exists(fs::path(dir) / "cam0")) return dir;
  throw InputError(dir, "not a EuRoC folder (no mav0/ or cam0/ inside)");
}

void writeMatrixRows(std::ostream& os, const Eigen::Isometry3d& T) {
  const Eigen::Matrix4d& M = T.matrix();
  os << "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  os << std::setprecision(12);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      os << M(r, c);
      if (!(r == 3 && c == 3)) os << ", ";
    }
    if (r < 3) os << "\n         ";
  }
  os << "]\n";
}

}  // namespace

CameraCalibration loadCameraCalibration(const std::string& sensor_yaml, const std::string& name) {
  const YAML::Node n = loadSensorYaml(sensor_yaml);
  CameraCalibration cam;
  cam.name = name;
  cam.T_B_C = readTransform(n, sensor_yaml);
  cam.rate_hz = n["rate_hz"] ? required<double>(n, "rate_hz", sensor_yaml) : 20.0;
  if (!(cam.rate_hz > 0.0)) throw InputError(sensor_yaml, "rate_hz must be positive");
  const auto res = requiredNumbers(n, "resolution", 2, sensor_yaml);
  for (double r : res)
    if (!(r >= 1 && r <= 32768 && r == std::floor(r)))
      throw InputError(sensor_yaml, "resolution must be two whole numbers of pixels in [1, 32768]");
  const std::string model = n["camera_model"] ? required<std::string>(n, "camera_model", sensor_yaml) : "pinhole";
  if (model != "pinhole") throw InputError(sensor_yaml, "unsupported camera_model '" + model + "' (only pinhole)");
  const auto k = requiredNumbers(n, "intrinsics", 4, sensor_yaml);
  if (!(k[0] > 0.0 && k[1] > 0.0)) throw InputError(sensor_yaml, "intrinsics: focal lengths must be positive");
  const auto dist = parseDistortionModel(required<std::string>(n, "distortion_model", sensor_yaml), sensor_yaml);
  const auto d = requiredNumbers(n, "distortion_coefficients", 4, sensor_yaml);
  cam.model = CameraModel(static_cast<int>(res[0]), static_cast<int>(res[1]), Eigen::Vector4d(k[0], k[1], k[2], k[3]),
                          dist, Eigen::Vector4d(d[0], d[1], d[2], d[3]));
  return cam;
}

ImuCalibration loadImuCalibration(const std::string& sensor_yaml) {
  const YAML::Node n = loadSensorYaml(sensor_yaml);
  ImuCalibration imu;
  imu.T_B_I = readTransform(n, sensor_yaml);
  auto positive = [&](const char* key, double& v) {
    if (!n[key]) return;  // EuRoC always has them; keep defaults otherwise
    v = required<double>(n, key, sensor_yaml);
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(sensor_yaml, std::string(key) + " must be positive");
  };
  positive("rate_hz", imu.rate_hz);
  positive("gyroscope_noise_density", imu.gyro_noise_density);
  positive("gyroscope_random_walk", imu.gyro_random_walk);
  positive("accelerometer_noise_density", imu.acc_noise_density);
  positive("accelerometer_random_walk", imu.acc_random_walk);
  return imu;
}

StereoCalibration loadStereoCalibration(const std::string& dataset_dir) {
  const std::string mav0 = resolveMav0(dataset_dir);
  StereoCalibration c;
  c.cam0 = loadCameraCalibration(mav0 + "/cam0/sensor.yaml", "cam0");
  c.cam1 = loadCameraCalibration(mav0 + "/cam1/sensor.yaml", "cam1");
  c.imu = loadImuCalibration(mav0 + "/imu0/sensor.yaml");
  if (c.cam0.model.width() != c.cam1.model.width() || c.cam0.model.height() != c.cam1.model.height())
    throw InputError(mav0 + "/cam1/sensor.yaml", "resolution differs from cam0's");
  return c;
}

StereoCalibration eurocDefaultCalibration() {
  // Values of the EuRoC MAV VI-sensor, from the dataset's own sensor.yaml files
  // (ASL/ETH Zurich; Burri et al., IJRR 2016).
  StereoCalibration c;
  auto make = [](const std::string& name, const double(&t)[12], const Eigen::Vector4d& k, const Eigen::Vector4d& d) {
    CameraCalibration cam;
    cam.name = name;
    Eigen::Matrix3d R;
    R << t[0], t[1], t[2], t[4], t[5], t[6], t[8], t[9], t[10];
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    cam.T_B_C.linear() = svd.matrixU() * svd.matrixV().transpose();
    cam.T_B_C.translation() = Eigen::Vector3d(t[3], t[7], t[11]);
    cam.rate_hz = 20.0;
    cam.model = CameraModel(752, 480, k, DistortionModel::kRadialTangential, d);
    return cam;
  };
  const double t0[12] = {0.0148655429818,  -0.999880929698,  0.00414029679422, -0.0216401454975,
                         0.999557249008,   0.0149672133247,  0.025715529948,   -0.064676986768,
                         -0.0257744366974, 0.00375618835797, 0.999660727178,   0.00981073058949};
  const double t1[12] = {0.0125552670891,  -0.999755099723, 0.0182237714554, -0.0198435579556,
                         0.999598781151,   0.0130119051815, 0.0251588363115, 0.0453689425024,
                         -0.0253898008918, 0.0179005838253, 0.999517347078,  0.00786212447038};
  c.cam0 = make("cam0", t0, Eigen::Vector4d(458.654, 457.296, 367.215, 248.375),
                Eigen::Vector4d(-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05));
  c.cam1 = make("cam1", t1, Eigen::Vector4d(457.587, 456.134, 379.999, 255.238),
                Eigen::Vector4d(-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05));
  return c;  // imu: ImuCalibration defaults are EuRoC's ADIS16448 values
}

void writeCameraCalibration(const std::string& sensor_yaml, const CameraCalibration& cam, const std::string& comment) {
  std::ofstream os(sensor_yaml);
  if (!os) throw InputError(sensor_yaml, "cannot write calibration file");
  const CameraModel& m = cam.model;
  os << "%YAML:1.0\n# General sensor definitions.\nsensor_type: camera\ncomment: " << comment
     << "\n\n# Sensor extrinsics wrt. the body-frame.\n";
  writeMatrixRows(os, cam.T_B_C);
  os << std::setprecision(12);
  os << "\n# Camera specific definitions.\nrate_hz: " << cam.rate_hz << "\nresolution: [" << m.width() << ", "
     << m.height() << "]\ncamera_model: pinhole\nintrinsics: [" << m.fu() << ", " << m.fv() << ", " << m.cu() << ", "
     << m.cv() << "] #fu, fv, cu, cv\ndistortion_model: " << toString(m.distortionModel())
     << "\ndistortion_coefficients: [" << m.distortion()(0) << ", " << m.distortion()(1) << ", " << m.distortion()(2)
     << ", " << m.distortion()(3) << "]\n\n";
  if (!os) throw InputError(sensor_yaml, "write failed");
}

void writeImuCalibration(const std::string& sensor_yaml, const ImuCalibration& imu) {
  std::ofstream os(sensor_yaml);
  if (!os) throw InputError(sensor_yaml, "cannot write calibration file");
  os << "%YAML:1.0\n#Default imu sensor yaml file\nsensor_type: imu\ncomment: VI-Sensor IMU (ADIS16448)\n\n"
        "# Sensor extrinsics wrt. the body-frame.\n";
  writeMatrixRows(os, imu.T_B_I);
  os << std::setprecision(6) << std::scientific;
  os << "rate_hz: " << std::defaultfloat << imu.rate_hz << "\n\n# inertial sensor noise model parameters (static)\n"
     << std::scientific << "gyroscope_noise_density: " << imu.gyro_noise_density
     << "     # [ rad / s / sqrt(Hz) ]   ( gyro \"white noise\" )\n"
     << "gyroscope_random_walk: " << imu.gyro_random_walk
     << "       # [ rad / s^2 / sqrt(Hz) ] ( gyro bias diffusion )\n"
     << "accelerometer_noise_density: " << imu.acc_noise_density
     << "  # [ m / s^2 / sqrt(Hz) ]   ( accel \"white noise\" )\n"
     << "accelerometer_random_walk: " << imu.acc_random_walk
     << "    # [ m / s^3 / sqrt(Hz) ].  ( accel bias diffusion )\n\n";
  if (!os) throw InputError(sensor_yaml, "write failed");
}

}  // namespace lmsckf
