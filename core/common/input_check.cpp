#include "common/input_check.h"

#include "common/error.h"

namespace lmsckf {

void checkImuFinite(const ImuSample& sample, const std::string& source) {
  if (!sample.gyro_radps.allFinite())
    throw InputError(source, "angular_velocity is not finite", InputFault::kNonFinite);
  if (!sample.acc_mps2.allFinite())
    throw InputError(source, "linear_acceleration is not finite", InputFault::kNonFinite);
}

void checkIncreasing(int64_t t_ns, int64_t previous_t_ns, const std::string& source, long line) {
  if (t_ns > previous_t_ns) return;
  const std::string what =
      "timestamp " + std::to_string(t_ns) + " does not increase (previous " + std::to_string(previous_t_ns) + ")";
  if (line >= 0) throw InputError(source, line, what, InputFault::kOutOfOrder);
  throw InputError(source, what, InputFault::kOutOfOrder);
}

void checkMonoImage(const cv::Mat& image, int width, int height, const std::string& source) {
  if (image.empty()) throw InputError(source, "empty image", InputFault::kWrongFormat);
  if (image.type() != CV_8UC1)
    throw InputError(source, "expected a mono8 (CV_8UC1) image, got OpenCV type " + std::to_string(image.type()),
                     InputFault::kWrongFormat);
  if (width > 0 && (image.cols != width || image.rows != height))
    throw InputError(source,
                     "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                         ", calibration says " + std::to_string(width) + "x" + std::to_string(height),
                     InputFault::kWrongFormat);
}

}  // namespace lmsckf
