#pragma once
// Joins cam0 and cam1 images that arrive on two topics into StereoImages by
// exact stamp. A missing right image travels as a 0x0 mono8 image (the
// replay publishes one when EuRoC lacks the cam1 PNG), so every frame is
// completed by its two messages and nothing waits on a timeout. Unmatched
// halves older than the newest completed pair are dropped and counted.
#include <cstdint>
#include <map>
#include <opencv2/core/mat.hpp>
#include <optional>

#include "common/types.h"

namespace lmsckf::pipeline {

/// Holds unmatched halves (at most max_pending stamps; the oldest are dropped beyond); takes the images by value
/// (cv::Mat shares pixels). Not thread-safe.
class StereoPairer {
 public:
  explicit StereoPairer(size_t max_pending = 8) : max_pending_(max_pending) {}

  /// `cam` 0 or 1; an empty Mat for cam1 means "no right image". Returns the pair once both halves of a stamp
  /// are in; a half not after the last completed pair is dropped (counted).
  std::optional<StereoImages> push(int cam, int64_t t_ns, cv::Mat image) {
    if (have_last_ && t_ns <= last_t_ns_) {
      ++drops_;
      return std::nullopt;
    }
    Half& h = pending_[t_ns];
    (cam == 0 ? h.cam0 : h.cam1) = std::move(image);
    (cam == 0 ? h.has0 : h.has1) = true;
    if (h.has0 && h.has1) {
      StereoImages out;
      out.t_ns = t_ns;
      out.cam0 = std::move(h.cam0);
      out.cam1 = std::move(h.cam1);
      // Everything older can no longer complete in order.
      for (auto it = pending_.begin(); it != pending_.end() && it->first <= t_ns;) {
        if (it->first < t_ns) ++drops_;
        it = pending_.erase(it);
      }
      have_last_ = true;
      last_t_ns_ = t_ns;
      return out;
    }
    while (pending_.size() > max_pending_) {
      pending_.erase(pending_.begin());
      ++drops_;
    }
    return std::nullopt;
  }
  uint64_t drops() const { return drops_; }  ///< late halves and incomplete stamps dropped so far

 private:
  struct Half {
    cv::Mat cam0, cam1;
    bool has0 = false, has1 = false;
  };
  size_t max_pending_;
  std::map<int64_t, Half> pending_;
  bool have_last_ = false;
  int64_t last_t_ns_ = 0;
  uint64_t drops_ = 0;
};

}  // namespace lmsckf::pipeline
