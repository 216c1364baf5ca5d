#pragma once
// Sensor calibration as EuRoC's sensor.yaml files give it. Extrinsics are
// T_B_S (pose of sensor S in body frame B: p_B = T_B_S * p_S), EuRoC's "T_BS".
#include <Eigen/Geometry>
#include <string>

#include "dataset/camera_model.h"

namespace lmsckf {

/// One camera: its intrinsics (CameraModel) and its pose in the body frame B.
struct CameraCalibration {
  std::string name;                                         ///< "cam0", "cam1"
  Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();  ///< camera in body
  double rate_hz = 20.0;
  CameraModel model;
};

/// The IMU: its pose in B and the continuous-time noise densities of sensor.yaml (Kalibr convention).
struct ImuCalibration {
  Eigen::Isometry3d T_B_I = Eigen::Isometry3d::Identity();  ///< IMU in body
  double rate_hz = 200.0;
  double gyro_noise_density = 1.6968e-4;  ///< rad/s/sqrt(Hz)
  double gyro_random_walk = 1.9393e-5;    ///< rad/s^2/sqrt(Hz)
  double acc_noise_density = 2.0e-3;      ///< m/s^2/sqrt(Hz)
  double acc_random_walk = 3.0e-3;        ///< m/s^3/sqrt(Hz)
};

/// Everything the pipeline needs of the rig; a value type (copied by every stage).
struct StereoCalibration {
  CameraCalibration cam0;
  CameraCalibration cam1;
  ImuCalibration imu;

  /// Camera-from-IMU transforms (what the filter uses): p_C = T_C_I * p_I.
  Eigen::Isometry3d T_C0_I() const { return cam0.T_B_C.inverse() * imu.T_B_I; }
  Eigen::Isometry3d T_C1_I() const { return cam1.T_B_C.inverse() * imu.T_B_I; }
  /// Right-from-left: p_C1 = T_C1_C0 * p_C0.
  Eigen::Isometry3d T_C1_C0() const { return cam1.T_B_C.inverse() * cam0.T_B_C; }
};

/// A 4x4 homogeneous matrix as read from a file -> an exact rigid transform
/// (rotation re-orthonormalized). Throws InputError(source) naming `key` when
/// the matrix is not finite, its rotation part is off by more than 1e-3 or
/// mirrored, or the last row is not [0 0 0 1].
Eigen::Isometry3d isometryFromMatrix(const Eigen::Matrix4d& M, const std::string& source, const std::string& key);

/// Reads one camera's sensor.yaml (EuRoC format, "%YAML:1.0" header allowed).
CameraCalibration loadCameraCalibration(const std::string& sensor_yaml, const std::string& name);
/// Reads imu0/sensor.yaml.
ImuCalibration loadImuCalibration(const std::string& sensor_yaml);
/// Reads mav0/{cam0,cam1,imu0}/sensor.yaml of a EuRoC folder (dir or dir/mav0).
StereoCalibration loadStereoCalibration(const std::string& dataset_dir);

/// Reads an lmsckf calibration file: one YAML file with the maps cam0, cam1,
/// imu0, each holding the keys of EuRoC's sensor.yaml (T_BS, resolution,
/// intrinsics, distortion_model, distortion_coefficients, rate_hz; the IMU
/// noise keys for imu0). Unknown keys are errors; every error names the file,
/// the map and the key.
StereoCalibration loadCalibrationFile(const std::string& yaml_file);
/// Writes one (17 significant digits: loads back bit-identical).
void writeCalibrationFile(const std::string& yaml_file, const StereoCalibration& calib);

/// The real EuRoC VI-sensor calibration (cam0/cam1/imu0 of the MAV), embedded
/// so that tools work without any file at hand.
StereoCalibration eurocDefaultCalibration();

/// Writes EuRoC-format sensor.yaml files (used by the synthetic generator).
void writeCameraCalibration(const std::string& sensor_yaml, const CameraCalibration& cam, const std::string& comment);
/// Writes imu0/sensor.yaml in the EuRoC format; throws InputError naming the file when it cannot be written.
void writeImuCalibration(const std::string& sensor_yaml, const ImuCalibration& imu);

}  // namespace lmsckf
