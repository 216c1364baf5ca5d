#pragma once
// What the DDS round-trip test sends: the first stereo pair and IMU rows of
// the bundled real EuRoC excerpt (tests/data/euroc_v101_excerpt), or a
// generated pair when the folder is absent. Shared by the publishing peer
// process and the receiving gtest so both know the exact expected bytes.
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/types.h"
#include "dataset/euroc_dataset.h"

namespace lmsckf::test {

struct RoundTripData {
  StereoImages stereo;
  std::vector<ImuSample> imu;
  bool real = false;
};

inline RoundTripData loadRoundTripData(const std::string& dataset_dir, size_t imu_count) {
  RoundTripData d;
  if (std::filesystem::is_directory(dataset_dir)) {
    const EurocDataset ds = EurocDataset::open(dataset_dir);
    for (const StereoEntry& e : ds.stereoPairs()) {
      if (!e.cam0.exists || !e.cam1 || !e.cam1->exists) continue;
      const auto& c0 = ds.calibration().cam0.model;
      const auto& c1 = ds.calibration().cam1.model;
      d.stereo.t_ns = e.t_ns;
      d.stereo.cam0 = loadMonoImage(e.cam0.path, c0.width(), c0.height());
      d.stereo.cam1 = loadMonoImage(e.cam1->path, c1.width(), c1.height());
      break;
    }
    ImuCsvReader imu = ds.openImu();
    ImuSample s;
    while (d.imu.size() < imu_count && imu.next(s)) d.imu.push_back(s);
    d.real = !d.stereo.cam0.empty();
  }
  if (!d.real) {
    d.stereo.t_ns = 1403715273262142976;
    d.stereo.cam0.create(480, 752, CV_8UC1);
    d.stereo.cam1.create(480, 752, CV_8UC1);
    for (int r = 0; r < 480; ++r)
      for (int c = 0; c < 752; ++c) {
        d.stereo.cam0.at<uint8_t>(r, c) = static_cast<uint8_t>((r * 13 + c * 3) & 0xff);
        d.stereo.cam1.at<uint8_t>(r, c) = static_cast<uint8_t>((r * 5 + c * 11 + 7) & 0xff);
      }
    d.imu.clear();
    for (size_t i = 0; i < imu_count; ++i) {
      ImuSample s;
      s.t_ns = d.stereo.t_ns + static_cast<int64_t>(i) * 5000000;
      s.gyro_radps = Eigen::Vector3d(0.001 * static_cast<double>(i), -0.02, 0.078);
      s.acc_mps2 = Eigen::Vector3d(9.8, 0.1 / (1.0 + static_cast<double>(i)), -0.3);
      d.imu.push_back(s);
    }
  }
  return d;
}

}  // namespace lmsckf::test
