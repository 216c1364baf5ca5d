#pragma once
// Reader for the EuRoC ASL folder layout:
//   <dir>/mav0/{cam0,cam1}/data.csv + data/<ns>.png + sensor.yaml
//   <dir>/mav0/imu0/data.csv + sensor.yaml
//   <dir>/mav0/state_groundtruth_estimate0/data.csv (optional)
//   <dir>/mav0/body.yaml (optional)
// <dir> may also be the mav0 folder itself. The image index (a few hundred
// bytes per frame) is read up front; images and IMU rows are streamed, so a
// whole sequence is never held in memory.
//
// Real-data quirks handled: header lines with spaces, CRLF line ends, rows
// whose image file is missing (kept with exists=false and reported),
// unsynchronized stereo rows (paired within a tolerance, unpaired left rows
// come out with an empty right image).
#include <cstdint>
#include <exception>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/types.h"
#include "dataset/calibration.h"
#include "dataset/ground_truth.h"

namespace lmsckf {

/// One row of camN/data.csv: the stamp and the image file.
struct ImageEntry {
  int64_t t_ns = 0;
  std::string path;  ///< absolute or relative to the working dir
  bool exists = false;
};

/// A cam0 image and the cam1 image paired with it.
struct StereoEntry {
  int64_t t_ns = 0;  ///< cam0 stamp
  ImageEntry cam0;
  std::optional<ImageEntry> cam1;  ///< nullopt when no right row is within tolerance
};

/// Streams imu0/data.csv. Rejects, with file and line: wrong column count,
/// non-numeric or non-finite fields, non-increasing timestamps (InputError
/// with the fault, common/error.h). A rejected row is consumed: the next
/// next() reads the row after it, checked against the last accepted stamp.
class ImuCsvReader {
 public:
  explicit ImuCsvReader(const std::string& csv_file);
  /// False at end of file.
  bool next(ImuSample& out);
  long lineNumber() const { return line_; }

 private:
  std::string file_;
  std::ifstream in_;
  long line_ = 0;
  int64_t last_t_ns_ = INT64_MIN;
  bool failed_ = false;  ///< a read error was reported
};

/// Reads one image (mono8 expected), checks it decodes and matches the
/// calibration's size. Throws InputError naming the file: kUndecodable
/// (missing, truncated, not an image) or kWrongFormat (depth, channels, size).
cv::Mat loadMonoImage(const std::string& path, int expected_width, int expected_height);

/// An indexed EuRoC ASL folder (calibration, image lists, stereo pairs, IMU and ground-truth paths); images
/// and IMU are read on demand. A value type; const use is thread-safe.
class EurocDataset {
 public:
  /// Opens and indexes a dataset; throws InputError naming the bad file.
  static EurocDataset open(const std::string& dir);

  const std::string& mav0Dir() const { return mav0_; }
  const StereoCalibration& calibration() const { return calib_; }
  const std::vector<ImageEntry>& cam0() const { return cam0_; }
  const std::vector<ImageEntry>& cam1() const { return cam1_; }
  /// cam0 rows paired with the cam1 row within `tolerance_ns` of them.
  std::vector<StereoEntry> stereoPairs(int64_t tolerance_ns = 2'000'000) const;

  std::string imuCsv() const { return mav0_ + "/imu0/data.csv"; }
  ImuCsvReader openImu() const { return ImuCsvReader(imuCsv()); }

  bool hasGroundTruth() const;
  std::string groundTruthCsv() const { return mav0_ + "/state_groundtruth_estimate0/data.csv"; }
  GroundTruth loadGroundTruth() const;

  /// Non-fatal oddities found while indexing (missing images, ...).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  std::string mav0_;
  StereoCalibration calib_;
  std::vector<ImageEntry> cam0_;
  std::vector<ImageEntry> cam1_;
  std::vector<std::string> warnings_;
};

/// Replays a dataset in timestamp order: IMU samples and stereo frames
/// interleaved (an IMU sample with the same stamp as a frame comes first).
/// The images of a frame are decoded one event early, by the next() that
/// returns the IMU sample just before it: a real-time replay then decodes
/// while it still waits for that sample's time, and publishes the frame on
/// time instead of one PNG decode late. Events are unchanged; an image that
/// cannot be read throws from the next() that would return its frame, a bad
/// IMU row from the next() that reaches it. Either way the player has moved
/// past the bad item: the caller may report it and call next() again (the
/// frame, or the row, is then missing from the stream; nothing else changes).
class EurocPlayer {
 public:
  struct Event {
    enum class Kind { kImu, kStereo } kind = Kind::kImu;
    ImuSample imu;
    StereoImages stereo;
  };
  struct Options {
    int64_t start_ns = INT64_MIN;  ///< skip everything before
    int64_t end_ns = INT64_MAX;    ///< stop after
    bool load_images = true;       ///< false: stereo events carry stamps only
  };
  EurocPlayer(const EurocDataset& dataset, Options options);
  explicit EurocPlayer(const EurocDataset& dataset) : EurocPlayer(dataset, Options{}) {}
  /// False when both streams are exhausted.
  bool next(Event& out);
  size_t framesTotal() const { return pairs_.size(); }
  size_t framesDone() const { return next_pair_; }

 private:
  const EurocDataset* dataset_;
  Options options_;
  std::vector<StereoEntry> pairs_;
  size_t next_pair_ = 0;
  ImuCsvReader imu_;
  std::optional<ImuSample> pending_imu_;
  bool imu_done_ = false;
  /// Images of pairs_[prefetched_pair_], decoded ahead (see the class comment).
  std::optional<size_t> prefetched_pair_;
  StereoImages prefetched_;
  std::exception_ptr deferred_error_;  ///< a bad IMU line met while looking ahead

  void readImuAhead();
  void prefetchNextFrame();
  void loadImages(const StereoEntry& p, StereoImages& out) const;
};

}  // namespace lmsckf
