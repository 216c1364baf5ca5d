#pragma once
// The fuzzed entry points (docs/quality.md): each feeds arbitrary bytes to one
// reader or conversion exactly as the program meets that input (a file on
// disk, a CDR payload from the network). An entry returns true when the input
// was accepted, false when it was rejected with the project's own error
// (InputError, ConfigError: the "clear error naming the input" the rules ask
// for). Anything else - a crash, a sanitizer report, any other exception -
// is a bug, and escapes to the caller: libFuzzer reports it, the regression
// test (test_fuzz_regressions) fails on it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/error.h"

namespace lmsckf::fuzz {

/// Runs `body`: true when it returns, false when it rejects the input with
/// the project's own error; anything else propagates (a finding).
template <typename F>
bool accepted(F&& body) {
  try {
    body();
    return true;
  } catch (const InputError&) {
    return false;
  } catch (const ConfigError&) {
    return false;
  }
}

/// imu0/data.csv through ImuCsvReader (a rejected row is skipped, as the player does).
bool imuCsv(const uint8_t* data, size_t size);
/// A ground-truth file (EuRoC CSV or TUM) through loadGroundTruth.
bool groundTruth(const uint8_t* data, size_t size);
/// cam0/data.csv (the image list) of an otherwise valid EuRoC folder through
/// EurocDataset::open, stereo pairing and a stamps-only replay.
bool imageList(const uint8_t* data, size_t size);
/// A sensor.yaml through loadCameraCalibration (then the camera model) and
/// loadImuCalibration; true when it is a valid camera calibration.
bool calibration(const uint8_t* data, size_t size);
/// A parameter file as the combined file (PipelineConfig::fromYaml: the
/// pipeline, enhance, tracker, gyro_bias and msckf sections) and as each
/// module's own file (EnhanceConfig, TrackerConfig, GyroBiasConfig, MsckfConfig).
bool config(const uint8_t* data, size_t size);
/// A ROS 1 bag through RosbagSource::open and a full replay with images.
bool rosbag(const uint8_t* data, size_t size);
/// A CDR payload (as a DDS reader receives it) deserialized into the message
/// type, then converted to the core type; an accepted message must survive
/// core -> message -> core unchanged.
bool ddsImage(const uint8_t* data, size_t size);
bool ddsImu(const uint8_t* data, size_t size);
bool ddsFeatures(const uint8_t* data, size_t size);
bool ddsGyroBias(const uint8_t* data, size_t size);
bool ddsOdometry(const uint8_t* data, size_t size);

struct Entry {
  const char* name;  ///< = the corpus folder tests/fuzz/corpus/<name> and the binary fuzz_<name>
  bool (*run)(const uint8_t* data, size_t size);
};
/// Every entry of this build (the DDS ones only with LMSCKF_BUILD_DDS).
const std::vector<Entry>& entries();

/// A scratch folder of this process (removed at exit), for entries whose
/// input is a file.
const std::string& scratchDir();
/// Writes `data` to scratchDir()/name and returns the path.
std::string writeScratch(const std::string& name, const uint8_t* data, size_t size);

}  // namespace lmsckf::fuzz
