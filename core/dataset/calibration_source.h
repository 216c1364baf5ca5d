#pragma once
// One entry point for a calibration given by the user (`--calib PATH` of the
// replay and the components, the graphs' `calib` variable).
#include <string>

#include "dataset/calibration.h"

namespace lmsckf {

/// The name that selects the embedded EuRoC VI-sensor calibration.
inline const std::string kEmbeddedEurocCalibration = "euroc";

/// `path` is, by what it is on disk:
///   a folder                   EuRoC layout (DIR or DIR/mav0 with {cam0,cam1,imu0}/sensor.yaml)
///   a Kalibr camchain          camchain-imucam.yaml; its imu.yaml is found beside it
///                              (dataset/kalibr_calibration.h) or given as "CAMCHAIN.yaml,IMU.yaml"
///   an lmsckf calibration file one YAML with cam0, cam1, imu0 (dataset/calibration.h)
///   "euroc"                    (and no such file) the embedded EuRoC calibration
/// Throws InputError naming the file and the key.
StereoCalibration loadCalibration(const std::string& path);

}  // namespace lmsckf
