#include "dataset/kalibr_calibration.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "dataset/yaml_file.h"

namespace lmsckf {
namespace {

YAML::Node loadYamlMap(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot open calibration file");
  try {
    YAML::Node n = YAML::LoadFile(file);
    if (!n.IsMap()) throw InputError(file, "expected a map of calibration keys");
    return n;
  } catch (const YAML::Exception& e) {
    throw InputError(file, std::string("YAML syntax error: ") + e.what());
  }
}

std::vector<double> numbers(const YAML::Node& n, const std::string& key, size_t count, const std::string& source) {
  if (!n[key]) throw InputError(source, "missing key '" + key + "'");
  std::vector<double> v;
  try {
    v = n[key].as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw InputError(source, "key '" + key + "' must be a list of numbers");
  }
  if (v.size() != count)
    throw InputError(
        source, "key '" + key + "' must have " + std::to_string(count) + " numbers, has " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x)) throw InputError(source, "key '" + key + "' has a non-finite number");
  return v;
}

double positive(const YAML::Node& n, const std::string& key, const std::string& source) {
  if (!n[key]) throw InputError(source, "missing key '" + key + "'");
  double v = 0.0;
  try {
    v = n[key].as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(source, "key '" + key + "' must be a number");
  }
  if (!(v > 0.0) || !std::isfinite(v)) throw InputError(source, "key '" + key + "' must be positive");
  return v;
}

Eigen::Isometry3d matrix4(const YAML::Node& n, const std::string& key, const std::string& source) {
  if (!n[key]) throw InputError(source, "missing key '" + key + "'");
  const YAML::Node rows = n[key];
  if (!rows.IsSequence() || rows.size() != 4) throw InputError(source, "key '" + key + "' must be 4 rows of 4 numbers");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    std::vector<double> row;
    try {
      row = rows[r].as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      throw InputError(source, "key '" + key + "' must be 4 rows of 4 numbers");
    }
    if (row.size() != 4) throw InputError(source, "key '" + key + "' must be 4 rows of 4 numbers");
    for (int c = 0; c < 4; ++c) M(r, c) = row[static_cast<size_t>(c)];
  }
  return isometryFromMatrix(M, source, key);
}

std::string text(const YAML::Node& n, const std::string& key, const std::string& source) {
  if (!n[key]) throw InputError(source, "missing key '" + key + "'");
  try {
    return n[key].as<std::string>();
  } catch (const YAML::Exception&) {
    throw InputError(source, "key '" + key + "' must be a string");
  }
}

/// One cam map; returns the camera with T_B_C = T_B_I * T_cam_imu^-1 filled in by the caller.
CameraCalibration readCamera(const YAML::Node& n, const std::string& source, const std::string& name,
                             Eigen::Isometry3d& T_C_I) {
  CameraCalibration cam;
  cam.name = name;
  T_C_I = matrix4(n, "T_cam_imu", source);
  const std::string model = n["camera_model"] ? text(n, "camera_model", source) : "pinhole";
  if (model != "pinhole") throw InputError(source, "unsupported camera_model '" + model + "' (only pinhole)");
  const auto k = numbers(n, "intrinsics", 4, source);
  if (!(k[0] > 0.0 && k[1] > 0.0)) throw InputError(source, "key 'intrinsics': focal lengths must be positive");
  const auto res = numbers(n, "resolution", 2, source);
  if (res[0] < 1 || res[1] < 1 || res[0] != std::floor(res[0]) || res[1] != std::floor(res[1]))
    throw InputError(source, "key 'resolution' must be two positive integers");
  const DistortionModel dist = parseDistortionModel(text(n, "distortion_model", source), source);
  const auto d = numbers(n, "distortion_coeffs", 4, source);
  if (n["timeshift_cam_imu"]) {
    double shift_s = 0.0;
    try {
      shift_s = n["timeshift_cam_imu"].as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(source, "key 'timeshift_cam_imu' must be a number");
    }
    // The graph applies no time offset between camera and IMU stamps; a large
    // one would bias every feature silently, so it must be fixed in the stamps.
    if (!(std::abs(shift_s) <= 1e-3))
      throw InputError(source, "key 'timeshift_cam_imu' is " + std::to_string(shift_s) +
                                   " s: only |shift| <= 1 ms is supported (correct the image stamps instead)");
  }
  cam.model = CameraModel(static_cast<int>(res[0]), static_cast<int>(res[1]), Eigen::Vector4d(k[0], k[1], k[2], k[3]),
                          dist, Eigen::Vector4d(d[0], d[1], d[2], d[3]));
  return cam;
}

YAML::Node rowsNode(const Eigen::Isometry3d& T) {
  YAML::Node rows(YAML::NodeType::Sequence);
  for (int r = 0; r < 4; ++r) {
    YAML::Node row(YAML::NodeType::Sequence);
    for (int c = 0; c < 4; ++c) row.push_back(T.matrix()(r, c));
    row.SetStyle(YAML::EmitterStyle::Flow);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

bool isKalibrCamchain(const std::string& yaml_file) {
  try {
    const YAML::Node n = YAML::LoadFile(yaml_file);
    return n.IsMap() && n["cam0"] && n["cam0"].IsMap() && n["cam0"]["T_cam_imu"];
  } catch (const YAML::Exception&) {
    return false;
  }
}

std::string findKalibrImuYaml(const std::string& camchain_yaml) {
  namespace fs = std::filesystem;
  const fs::path p(camchain_yaml);
  const fs::path beside = p.parent_path() / "imu.yaml";
  if (fs::exists(beside)) return beside.string();
  std::string name = p.filename().string();
  const std::string tag = "camchain-imucam";
  const auto pos = name.find(tag);
  if (pos != std::string::npos) {
    name.replace(pos, tag.size(), "imu");
    if (fs::exists(p.parent_path() / name)) return (p.parent_path() / name).string();
  }
  return "";
}

ImuCalibration loadKalibrImu(const std::string& imu_yaml) {
  const YAML::Node imu_root = loadYamlMap(imu_yaml);
  // Kalibr's output imu-*.yaml nests the keys under imu0; its input imu.yaml is flat.
  const bool nested = imu_root["imu0"] && imu_root["imu0"].IsMap();
  const YAML::Node imu = nested ? imu_root["imu0"] : imu_root;
  const std::string source = nested ? imu_yaml + " (imu0)" : imu_yaml;
  ImuCalibration c;
  c.T_B_I = Eigen::Isometry3d::Identity();
  if (imu["T_i_b"]) c.T_B_I = matrix4(imu, "T_i_b", source).inverse();
  c.rate_hz = positive(imu, "update_rate", source);
  c.gyro_noise_density = positive(imu, "gyroscope_noise_density", source);
  c.gyro_random_walk = positive(imu, "gyroscope_random_walk", source);
  c.acc_noise_density = positive(imu, "accelerometer_noise_density", source);
  c.acc_random_walk = positive(imu, "accelerometer_random_walk", source);
  return c;
}

StereoCalibration loadKalibrCalibration(const std::string& camchain_yaml, const std::string& imu_yaml) {
  const YAML::Node chain = loadYamlMap(camchain_yaml);
  StereoCalibration c;
  c.imu = loadKalibrImu(imu_yaml);

  Eigen::Isometry3d T_C0_I, T_C1_I;
  for (const char* cam : {"cam0", "cam1"}) {
    if (!chain[cam] || !chain[cam].IsMap())
      throw InputError(camchain_yaml, std::string("missing map '") + cam + "' (a stereo camchain has cam0 and cam1)");
    const std::string source = camchain_yaml + " (" + cam + ")";
    const bool first = std::string(cam) == "cam0";
    CameraCalibration cc = readCamera(chain[cam], source, cam, first ? T_C0_I : T_C1_I);
    cc.T_B_C = c.imu.T_B_I * (first ? T_C0_I : T_C1_I).inverse();
    (first ? c.cam0 : c.cam1) = cc;
  }
  if (chain["cam1"]["T_cn_cnm1"]) {
    const std::string source = camchain_yaml + " (cam1)";
    const Eigen::Isometry3d given = matrix4(chain["cam1"], "T_cn_cnm1", source);
    const Eigen::Isometry3d implied = T_C1_I * T_C0_I.inverse();
    const double dR = (given.linear() - implied.linear()).norm();
    const double dt = (given.translation() - implied.translation()).norm();
    if (dR > 1e-6 || dt > 1e-6)
      throw InputError(source, "key 'T_cn_cnm1' disagrees with the T_cam_imu of cam0 and cam1 (rotation " +
                                   std::to_string(dR) + ", translation " + std::to_string(dt) + " m)");
  }
  if (c.cam0.model.width() != c.cam1.model.width() || c.cam0.model.height() != c.cam1.model.height())
    throw InputError(camchain_yaml + " (cam1)", "resolution differs from cam0's");
  return c;
}

void writeKalibrCalibration(const std::string& camchain_yaml, const std::string& imu_yaml,
                            const StereoCalibration& calib) {
  YAML::Node chain;
  for (int i = 0; i < 2; ++i) {
    const CameraCalibration& cam = i == 0 ? calib.cam0 : calib.cam1;
    const CameraModel& m = cam.model;
    YAML::Node n;
    n["T_cam_imu"] = rowsNode(i == 0 ? calib.T_C0_I() : calib.T_C1_I());
    if (i == 1) n["T_cn_cnm1"] = rowsNode(calib.T_C1_C0());
    n["camera_model"] = "pinhole";
    n["distortion_coeffs"] = flowSequence({m.distortion()(0), m.distortion()(1), m.distortion()(2), m.distortion()(3)});
    n["distortion_model"] = m.distortionModel() == DistortionModel::kRadialTangential ? "radtan" : "equidistant";
    n["intrinsics"] = flowSequence({m.fu(), m.fv(), m.cu(), m.cv()});
    n["resolution"] = flowSequence({static_cast<double>(m.width()), static_cast<double>(m.height())});
    n["rostopic"] = "/" + cam.name + "/image_raw";
    n["timeshift_cam_imu"] = 0.0;
    chain[i == 0 ? "cam0" : "cam1"] = n;
  }
  writeYamlFile(camchain_yaml, chain);
  YAML::Node imu;
  imu["accelerometer_noise_density"] = calib.imu.acc_noise_density;
  imu["accelerometer_random_walk"] = calib.imu.acc_random_walk;
  imu["gyroscope_noise_density"] = calib.imu.gyro_noise_density;
  imu["gyroscope_random_walk"] = calib.imu.gyro_random_walk;
  imu["rostopic"] = "/imu0";
  imu["update_rate"] = calib.imu.rate_hz;
  writeYamlFile(imu_yaml, imu);
}

}  // namespace lmsckf
