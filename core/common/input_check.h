#pragma once
// The rules that make one input item bad, written once: the dataset readers,
// the DDS conversions and the input policy (pipeline/input_guard.h) all call
// these, so the offline runner and the components reject the same items for
// the same reason. Each throws InputError naming `source` (file[:line], or
// topic and stamp) with the fault the policy counts.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>

#include "common/types.h"

namespace lmsckf {

/// kNonFinite when a rate or an acceleration is NaN or infinite.
void checkImuFinite(const ImuSample& sample, const std::string& source);
/// kOutOfOrder when `t_ns` <= `previous_t_ns` (a duplicate stamp included):
/// "timestamp T does not increase (previous P)". `line` < 0: no line.
void checkIncreasing(int64_t t_ns, int64_t previous_t_ns, const std::string& source, long line = -1);
/// kWrongFormat unless `image` is a non-empty CV_8UC1 (mono8) image of
/// `width` x `height` pixels ("image is WxH, calibration says WxH"); a
/// `width` <= 0 accepts any size.
void checkMonoImage(const cv::Mat& image, int width, int height, const std::string& source);

}  // namespace lmsckf
