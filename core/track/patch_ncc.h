#pragma once
// Patch appearance checks for KLT results: bilinear patch sampling and
// zero-mean normalized cross-correlation (ZNCC). ZNCC ignores gain and
// offset, so it judges the match KLT (which minimises a plain SSD) found, even
// when the light changes between the frames.
#include <opencv2/core.hpp>
#include <vector>

namespace lmsckf::track {

/// Fills `out` with the (2r+1)^2 grey values of mono8 `img` around p
/// (bilinear, row-major). False when the patch does not fit in the image.
bool samplePatch(const cv::Mat& img, const cv::Point2f& p, int r, float* out);

/// ZNCC of two patches of n values in [-1, 1]; 0 when either is flat
/// (variance below min_variance grey levels^2: nothing to correlate).
double zncc(const float* a, const float* b, int n, double min_variance = 1.0);

}  // namespace lmsckf::track
