#pragma once
// A recorded stereo + IMU sequence, whatever it is stored in, as the replay
// and the converters see it: the cam0 frame stamps (for windows and loops),
// non-fatal warnings, and players that stream events in timestamp order.
// Implementations: EurocFolderSource (here) and RosbagSource
// (dataset_bag/rosbag_source.h, which also has openSequence() for both).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dataset/euroc_dataset.h"

namespace lmsckf {

/// Streams one pass over a sequence: IMU samples and stereo frames merged by
/// stamp (an IMU sample with the same stamp as a frame comes first), within
/// Options::start_ns..end_ns. A player is single-threaded.
class SequencePlayer {
 public:
  using Event = EurocPlayer::Event;
  using Options = EurocPlayer::Options;
  virtual ~SequencePlayer() = default;
  /// False when both streams are exhausted. Throws InputError for a frame
  /// that cannot be read; the player has then moved past it (the caller may
  /// report it and call next() again).
  virtual bool next(Event& out) = 0;
  virtual size_t framesTotal() const = 0;  ///< frames inside the window
  virtual size_t framesDone() const = 0;
};

/// A stereo + IMU sequence to run (EuRoC folder or ROS 1 bag): frame stamps, images and IMU in time order.
/// Implementations own their files; not thread-safe.
class SequenceSource {
 public:
  virtual ~SequenceSource() = default;
  /// The path the sequence was opened from (for messages).
  virtual const std::string& name() const = 0;
  /// Stamps of the stereo frames (cam0), increasing.
  virtual const std::vector<int64_t>& frameStamps() const = 0;
  /// Non-fatal oddities found while opening (missing images, ...).
  virtual const std::vector<std::string>& warnings() const = 0;
  /// A new pass over the sequence; the source must outlive the player.
  virtual std::unique_ptr<SequencePlayer> play(const SequencePlayer::Options& options) const = 0;
};

/// A EuRoC ASL folder (EurocDataset + EurocPlayer).
class EurocFolderSource : public SequenceSource {
 public:
  /// Throws InputError like EurocDataset::open.
  explicit EurocFolderSource(const std::string& dir);
  const EurocDataset& dataset() const { return dataset_; }
  const std::string& name() const override { return dir_; }
  const std::vector<int64_t>& frameStamps() const override { return frame_stamps_ns_; }
  const std::vector<std::string>& warnings() const override { return dataset_.warnings(); }
  std::unique_ptr<SequencePlayer> play(const SequencePlayer::Options& options) const override;

 private:
  std::string dir_;
  EurocDataset dataset_;
  std::vector<int64_t> frame_stamps_ns_;
};

}  // namespace lmsckf
