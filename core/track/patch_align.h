#pragma once
// Alignment of an image to a stored patch: translation, with gain and offset
// normalised away (inverse-compositional Lucas-Kanade, Baker & Matthews 2004,
// on zero-mean unit-variance patches). The tracker aligns each track's
// current image to the patch where the track was born: frame-to-frame KLT
// accumulates a random walk and, on smooth texture or through the distorted
// image border, a slow slide of 0.1-0.4 px per frame, which the ZNCC with the
// birth patch cannot see (a smooth patch shifted by 2 px still correlates at
// 0.95). Aligning to the birth patch measures that drift in pixels.
#include <opencv2/core.hpp>
#include <vector>

namespace lmsckf::track {

/// A patch of side 2r+1 prepared for alignment: zero-mean unit-variance
/// values, their gradients, and the inverse of the 2x2 Gauss-Newton matrix.
struct AlignTemplate {
  int r = 0;
  std::vector<float> values;    ///< normalised, row-major (2r+1)^2
  std::vector<float> gx, gy;    ///< central differences of the normalised values
  double h_inv[3] = {0, 0, 0};  ///< inverse Hessian, symmetric: [xx, xy, yy]
};

/// Builds the template from mono8 `img` around p (bilinear). False when the
/// patch (plus the 1 px needed for gradients) leaves the image, is flat
/// (variance below min_variance grey levels^2) or is an edge without a corner
/// (the smaller eigenvalue of the normalised structure tensor is below
/// min_eig per pixel: translation along the edge is not observable).
bool makeAlignTemplate(const cv::Mat& img, const cv::Point2f& p, int r, AlignTemplate& out, double min_variance = 1.0,
                       double min_eig = 1e-3);

/// Outcome of one patch alignment (positions in px of the image aligned in).
struct AlignResult {
  bool converged = false;  ///< the update fell below eps_px within max_iterations
  cv::Point2f p;           ///< aligned position (the start when not converged)
  int iterations = 0;
};

/// Finds the position near `start` where mono8 `img` best matches `tpl`
/// (gain and offset free). Fails (converged = false) when the patch leaves
/// the image, becomes flat, or the iteration diverges beyond max_shift_px.
/// `scratch` (resized to the patch) avoids an allocation per call.
AlignResult alignToTemplate(const cv::Mat& img, const AlignTemplate& tpl, const cv::Point2f& start,
                            int max_iterations = 10, double eps_px = 0.02, double max_shift_px = 4.0,
                            std::vector<float>* scratch = nullptr);

}  // namespace lmsckf::track
