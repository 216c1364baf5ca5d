#pragma once
// Kalibr's calibration files, as OpenVINS, VINS-Fusion and Basalt read them:
//   camchain-imucam.yaml  cam0/cam1 maps: T_cam_imu (4x4 nested list, p_C = T_cam_imu * p_I),
//                         camera_model (pinhole), intrinsics [fu fv cu cv], distortion_model
//                         (radtan | equidistant), distortion_coeffs (4), resolution [w h],
//                         optional T_cn_cnm1 (cam1 from cam0: checked against the T_cam_imu pair),
//                         timeshift_cam_imu (s, must be |.| <= 1 ms: the graph has no time offsets)
//   imu.yaml              gyroscope/accelerometer noise density and random walk, update_rate
//                         (Hz), either flat (Kalibr's input file) or under an imu0 map (its
//                         output imu-*.yaml, whose optional T_i_b gives the body frame)
// The body frame is the IMU's unless imu.yaml has T_i_b.
#include <string>

#include "dataset/calibration.h"

namespace lmsckf {

/// Reads a camchain-imucam.yaml and an imu.yaml. Throws InputError naming the
/// file and the key (e.g. "camchain.yaml (cam1): missing key 'intrinsics'").
StereoCalibration loadKalibrCalibration(const std::string& camchain_yaml, const std::string& imu_yaml);

/// Reads an imu.yaml alone (flat or under imu0; update_rate and the four noise keys required).
ImuCalibration loadKalibrImu(const std::string& imu_yaml);

/// True when `yaml_file` is a Kalibr camchain (a cam0 map with T_cam_imu).
bool isKalibrCamchain(const std::string& yaml_file);

/// The imu.yaml belonging to a camchain: "imu.yaml" beside it, else the
/// camchain's name with "camchain-imucam" replaced by "imu" (Kalibr's output
/// naming). "" when neither exists.
std::string findKalibrImuYaml(const std::string& camchain_yaml);

/// Writes `calib` as Kalibr files (used by tests and for users who switch tools).
void writeKalibrCalibration(const std::string& camchain_yaml, const std::string& imu_yaml,
                            const StereoCalibration& calib);

}  // namespace lmsckf
