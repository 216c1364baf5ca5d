#include "common/image_noise.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>

namespace lmsckf {

double noiseSigmaGrey(const cv::Mat& img, int step) {
  CV_Assert(img.type() == CV_8UC1);
  step = std::max(step, 1);
  if (img.rows < 3 || img.cols < 3) return 0.0;
  // |N * I| <= 16 * 255: a histogram gives the median without sorting.
  constexpr int kMaxResponse = 16 * 255;
  std::array<uint32_t, kMaxResponse + 1> hist{};
  uint64_t n = 0;
  for (int v = 1; v + 1 < img.rows; v += step) {
    const uint8_t* a = img.ptr<uint8_t>(v - 1);
    const uint8_t* b = img.ptr<uint8_t>(v);
    const uint8_t* c = img.ptr<uint8_t>(v + 1);
    for (int u = 1; u + 1 < img.cols; u += step) {
      const int r =
          (a[u - 1] - 2 * a[u] + a[u + 1]) - 2 * (b[u - 1] - 2 * b[u] + b[u + 1]) + (c[u - 1] - 2 * c[u] + c[u + 1]);
      ++hist[size_t(std::abs(r))];
      ++n;
    }
  }
  if (n == 0) return 0.0;
  uint64_t below = 0;
  int median = 0;
  while (median < kMaxResponse && (below + hist[size_t(median)]) * 2 <= n) below += hist[size_t(median++)];
  // Integer responses: a median of 0 on a clean synthetic image means
  // "below one grey level", not "no noise at all"; half a step is the
  // quantisation floor.
  const double med = std::max(double(median), 0.5);
  return med / (0.6745 * 6.0);
}

}  // namespace lmsckf
