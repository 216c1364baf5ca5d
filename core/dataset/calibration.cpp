#include "dataset/calibration.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/error.h"
#include "dataset/yaml_file.h"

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
  return isometryFromMatrix(M, file, "T_BS");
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

CameraCalibration cameraFromNode(const YAML::Node& n, const std::string& source, const std::string& name) {
  CameraCalibration cam;
  cam.name = name;
  cam.T_B_C = readTransform(n, source);
  cam.rate_hz = n["rate_hz"] ? required<double>(n, "rate_hz", source) : 20.0;
  if (!(cam.rate_hz > 0.0)) throw InputError(source, "rate_hz must be positive");
  const auto res = requiredNumbers(n, "resolution", 2, source);
  for (double r : res)
    if (!(r >= 1 && r <= 32768 && r == std::floor(r)))
      throw InputError(source, "resolution must be two whole numbers of pixels in [1, 32768]");
  const std::string model = n["camera_model"] ? required<std::string>(n, "camera_model", source) : "pinhole";
  if (model != "pinhole") throw InputError(source, "unsupported camera_model '" + model + "' (only pinhole)");
  const auto k = requiredNumbers(n, "intrinsics", 4, source);
  if (!(k[0] > 0.0 && k[1] > 0.0)) throw InputError(source, "intrinsics: focal lengths must be positive");
  const auto dist = parseDistortionModel(required<std::string>(n, "distortion_model", source), source);
  const auto d = requiredNumbers(n, "distortion_coefficients", 4, source);
  cam.model = CameraModel(static_cast<int>(res[0]), static_cast<int>(res[1]), Eigen::Vector4d(k[0], k[1], k[2], k[3]),
                          dist, Eigen::Vector4d(d[0], d[1], d[2], d[3]));
  return cam;
}

ImuCalibration imuFromNode(const YAML::Node& n, const std::string& source) {
  ImuCalibration imu;
  imu.T_B_I = readTransform(n, source);
  auto positive = [&](const char* key, double& v) {
    if (!n[key]) return;  // EuRoC always has them; keep defaults otherwise
    v = required<double>(n, key, source);
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(source, std::string(key) + " must be positive");
  };
  positive("rate_hz", imu.rate_hz);
  positive("gyroscope_noise_density", imu.gyro_noise_density);
  positive("gyroscope_random_walk", imu.gyro_random_walk);
  positive("accelerometer_noise_density", imu.acc_noise_density);
  positive("accelerometer_random_walk", imu.acc_random_walk);
  return imu;
}

void checkSameResolution(const StereoCalibration& c, const std::string& cam1_source) {
  if (c.cam0.model.width() != c.cam1.model.width() || c.cam0.model.height() != c.cam1.model.height())
    throw InputError(cam1_source, "resolution differs from cam0's");
}

// Keys of one sensor map in the single-file format (EuRoC's sensor.yaml keys).
void checkKeys(const YAML::Node& n, const std::string& source, std::initializer_list<const char*> known) {
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    bool ok = key == "sensor_type" || key == "comment";
    for (const char* k : known) ok = ok || key == k;
    if (!ok) throw InputError(source, "unknown key '" + key + "'");
  }
}

YAML::Node transformNode(const Eigen::Isometry3d& T) {
  YAML::Node t;
  t["rows"] = 4;
  t["cols"] = 4;
  YAML::Node data(YAML::NodeType::Sequence);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) data.push_back(T.matrix()(r, c));
  data.SetStyle(YAML::EmitterStyle::Flow);
  t["data"] = data;
  return t;
}

}  // namespace

Eigen::Isometry3d isometryFromMatrix(const Eigen::Matrix4d& M, const std::string& source, const std::string& key) {
  if (!M.allFinite()) throw InputError(source, "key '" + key + "' has a non-finite number");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0.0)
    throw InputError(source, key + " rotation part is not a rotation matrix");
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw InputError(source, key + " last row is not [0 0 0 1]");
  // Re-orthonormalize: files print 12 or so digits; the filter wants an exact rotation.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * svd.matrixV().transpose();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

CameraCalibration loadCameraCalibration(const std::string& sensor_yaml, const std::string& name) {
  return cameraFromNode(loadSensorYaml(sensor_yaml), sensor_yaml, name);
}

ImuCalibration loadImuCalibration(const std::string& sensor_yaml) {
  return imuFromNode(loadSensorYaml(sensor_yaml), sensor_yaml);
}

StereoCalibration loadStereoCalibration(const std::string& dataset_dir) {
  const std::string mav0 = resolveMav0(dataset_dir);
  StereoCalibration c;
  c.cam0 = loadCameraCalibration(mav0 + "/cam0/sensor.yaml", "cam0");
  c.cam1 = loadCameraCalibration(mav0 + "/cam1/sensor.yaml", "cam1");
  c.imu = loadImuCalibration(mav0 + "/imu0/sensor.yaml");
  checkSameResolution(c, mav0 + "/cam1/sensor.yaml");
  return c;
}

StereoCalibration loadCalibrationFile(const std::string& yaml_file) {
  const YAML::Node root = loadSensorYaml(yaml_file);
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "cam0" && key != "cam1" && key != "imu0")
      throw InputError(yaml_file, "unknown key '" + key + "' (expected cam0, cam1, imu0)");
  }
  auto section = [&](const char* key) {
    if (!root[key] || !root[key].IsMap()) throw InputError(yaml_file, std::string("missing map '") + key + "'");
    return root[key];
  };
  const char* cam_keys[] = {
      "T_BS", "rate_hz", "resolution", "camera_model", "intrinsics", "distortion_model", "distortion_coefficients"};
  StereoCalibration c;
  for (const char* cam : {"cam0", "cam1"}) {
    const YAML::Node n = section(cam);
    const std::string source = yaml_file + " (" + cam + ")";
    checkKeys(n, source, {cam_keys[0], cam_keys[1], cam_keys[2], cam_keys[3], cam_keys[4], cam_keys[5], cam_keys[6]});
    (std::string(cam) == "cam0" ? c.cam0 : c.cam1) = cameraFromNode(n, source, cam);
  }
  const YAML::Node imu = section("imu0");
  checkKeys(imu, yaml_file + " (imu0)",
            {"T_BS", "rate_hz", "gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
             "accelerometer_random_walk"});
  c.imu = imuFromNode(imu, yaml_file + " (imu0)");
  checkSameResolution(c, yaml_file + " (cam1)");
  return c;
}

void writeCalibrationFile(const std::string& yaml_file, const StereoCalibration& calib) {
  YAML::Node root;
  for (const CameraCalibration* cam : {&calib.cam0, &calib.cam1}) {
    const CameraModel& m = cam->model;
    YAML::Node n;
    n["T_BS"] = transformNode(cam->T_B_C);
    n["rate_hz"] = cam->rate_hz;
    n["resolution"] = flowSequence({static_cast<double>(m.width()), static_cast<double>(m.height())});
    n["camera_model"] = "pinhole";
    n["intrinsics"] = flowSequence({m.fu(), m.fv(), m.cu(), m.cv()});
    n["distortion_model"] = toString(m.distortionModel());
    n["distortion_coefficients"] =
        flowSequence({m.distortion()(0), m.distortion()(1), m.distortion()(2), m.distortion()(3)});
    root[cam == &calib.cam0 ? "cam0" : "cam1"] = n;
  }
  YAML::Node imu;
  imu["T_BS"] = transformNode(calib.imu.T_B_I);
  imu["rate_hz"] = calib.imu.rate_hz;
  imu["gyroscope_noise_density"] = calib.imu.gyro_noise_density;
  imu["gyroscope_random_walk"] = calib.imu.gyro_random_walk;
  imu["accelerometer_noise_density"] = calib.imu.acc_noise_density;
  imu["accelerometer_random_walk"] = calib.imu.acc_random_walk;
  root["imu0"] = imu;
  writeYamlFile(
      yaml_file, root,
      "# lmsckf calibration (dataset/calibration.h)\n# T_BS: sensor in body frame (p_B = T_BS * p_S), row-major "
      "4x4; units as EuRoC's sensor.yaml\n");
}

StereoCalibration eurocDefaultCalibration() {
  // Values of the EuRoC MAV VI-sensor, from the dataset's own sensor.yaml files
  // (ASL/ETH Zurich; Burri et al., IJRR 2016).
  StereoCalibration c;
  auto make = [](const std::string& name, const double(&t)[12], const Eigen::Vector4d& k, const Eigen::Vector4d& d) {
    CameraCalibration cam;
    cam.name = name;
    Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 12; ++i) M(i / 4, i % 4) = t[i];
    cam.T_B_C = isometryFromMatrix(M, "embedded EuRoC calibration", name);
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
