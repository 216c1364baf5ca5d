#pragma once
// ROS 1 bags as EuRoC ships its sequences (the "ROS bag" downloads):
//   /cam0/image_raw, /cam1/image_raw  sensor_msgs/Image, mono8, 752x480, 20 Hz
//   /imu0                             sensor_msgs/Imu, 200 Hz
// read and written with Debian's rosbag_storage (never by parsing the format
// by hand). Stamps are the messages' header stamps, in integer nanoseconds.
//
// RosbagSource::open checks the whole bag up front, reading only the image
// headers (not the pixels) and the IMU messages, so bad input fails before
// anything is published: not a bag / truncated (no index), missing topic,
// wrong message type, encoding other than mono8, image size different from
// the calibration's (or from the first image's), data length != step x
// height, non-increasing stamps per topic, non-finite IMU values. Every error
// is an InputError naming the bag and the topic. Stereo pairing is that of
// the folder reader (cam1 within 2 ms of cam0, else an empty right image).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/types.h"
#include "dataset/sequence_source.h"

namespace lmsckf {

/// Topic names of the three streams (EuRoC's by default).
struct RosbagTopics {
  std::string cam0 = "/cam0/image_raw";
  std::string cam1 = "/cam1/image_raw";
  std::string imu = "/imu0";
};

/// How RosbagSource::open reads and checks a bag.
struct RosbagSourceOptions {
  RosbagTopics topics;
  int64_t stereo_tolerance_ns = 2'000'000;  ///< cam1 stamp within this of cam0's pairs them, ns
  /// Required image size (e.g. from a calibration); 0: every image must have the first cam0 image's size.
  int expected_width = 0;
  int expected_height = 0;
};

/// An opened, checked bag (SequenceSource): keeps the bag open with its image index and the IMU samples in memory;
/// play() reads the pixels. Its players must not outlive it.
class RosbagSource : public SequenceSource {
 public:
  /// Opens and checks `bag_file`; throws InputError (see the file comment).
  static std::unique_ptr<RosbagSource> open(const std::string& bag_file, const RosbagSourceOptions& options = {});
  ~RosbagSource() override;

  const std::string& name() const override;
  const std::vector<int64_t>& frameStamps() const override;
  const std::vector<std::string>& warnings() const override;
  std::unique_ptr<SequencePlayer> play(const SequencePlayer::Options& options) const override;

  size_t cam1Count() const;  ///< cam1 messages in the bag
  size_t imuCount() const;   ///< IMU messages in the bag
  int imageWidth() const;    ///< px, of every image
  int imageHeight() const;   ///< px

  struct Impl;  ///< the bag and its index (defined in rosbag_source.cpp)

 private:
  explicit RosbagSource(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// A bag file or a EuRoC folder, by what `path` is. For a bag, `calib_dir`
/// (anything dataset/calibration_source.h loads; "" = none) fixes the
/// required image size; a folder has its own calibration, so `calib_dir` must
/// then be empty. Throws InputError.
std::unique_ptr<SequenceSource> openSequence(const std::string& path, const std::string& calib_dir = "");

/// Writes a EuRoC folder into a ROS 1 bag with EuRoC's topics and types: every
/// cam0/cam1 image that exists (own stamp, frame_id cam0/cam1, mono8) and
/// every IMU row (frame_id imu0, orientation unknown: covariance[0] = -1 as
/// REP 145 says), in stamp order, bag time = header stamp.
struct BagWriteSummary {
  size_t cam0 = 0, cam1 = 0, imu = 0;  ///< messages written per stream
  std::vector<std::string> skipped;    ///< images that could not be read (not written)
};
/// Writes the bag (see BagWriteSummary); throws InputError for a bad folder, a stamp that is not a ROS 1 time or
/// a bag that cannot be written.
BagWriteSummary writeFolderToBag(const std::string& dataset_dir, const std::string& bag_file,
                                 const RosbagTopics& topics = {});

}  // namespace lmsckf
