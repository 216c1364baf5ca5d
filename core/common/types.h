#pragma once
// Plain data passed between pipeline stages. Timestamps are integer
// nanoseconds end to end; conversion to seconds happens only inside math.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core/mat.hpp>

namespace lmsckf {

/// One IMU reading, in the IMU frame I.
struct ImuSample {
  int64_t t_ns = 0;                                      ///< sensor stamp, ns
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  ///< angular rate of I, in I
  Eigen::Vector3d acc_mps2 = Eigen::Vector3d::Zero();    ///< specific force, in I
};

/// A stereo pair as it comes off the cameras (mono8, CV_8UC1). `cam1` may be
/// empty when the right image is missing; consumers must cope.
/// cv::Mat shares pixels on copy: a consumer that modifies them in place must clone() first.
struct StereoImages {
  int64_t t_ns = 0;  ///< cam0 stamp, ns
  cv::Mat cam0;      ///< left image
  cv::Mat cam1;      ///< right image, or empty
  bool hasCam1() const { return !cam1.empty(); }
};

inline constexpr double kNsToS = 1e-9;
inline constexpr int64_t kSToNs = 1000000000LL;
/// ns -> s.
inline double toSeconds(int64_t t_ns) {
  return static_cast<double>(t_ns) * kNsToS;
}
/// s -> ns, rounded to the nearest nanosecond (half away from zero).
inline int64_t toNanoseconds(double t_s) {
  return static_cast<int64_t>(t_s * 1e9 + (t_s >= 0 ? 0.5 : -0.5));
}

}  // namespace lmsckf
