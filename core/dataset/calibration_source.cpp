#include "dataset/calibration_source.h"

#include <filesystem>

#include "common/error.h"
#include "dataset/kalibr_calibration.h"

namespace lmsckf {

StereoCalibration loadCalibration(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("--calib", "empty calibration path");
  const auto comma = path.find(',');
  if (comma != std::string::npos) {
    const std::string chain = path.substr(0, comma), imu = path.substr(comma + 1);
    if (!isKalibrCamchain(chain))
      throw InputError(chain, "not a Kalibr camchain (no cam0 map with T_cam_imu); CAMCHAIN,IMU is for Kalibr files");
    return loadKalibrCalibration(chain, imu);
  }
  if (fs::is_directory(path)) return loadStereoCalibration(path);
  if (!fs::exists(path)) {
    if (path == kEmbeddedEurocCalibration) return eurocDefaultCalibration();
    throw InputError(path,
                     "does not exist (expected a EuRoC folder, a Kalibr camchain-imucam.yaml, an lmsckf "
                     "calibration YAML, or '" +
                         kEmbeddedEurocCalibration + "')");
  }
  if (isKalibrCamchain(path)) {
    const std::string imu = findKalibrImuYaml(path);
    if (imu.empty())
      throw InputError(path,
                       "Kalibr camchain without IMU noise: put imu.yaml beside it or pass CAMCHAIN.yaml,IMU.yaml");
    return loadKalibrCalibration(path, imu);
  }
  return loadCalibrationFile(path);
}

}  // namespace lmsckf
