#pragma once
// CLAHE (Zuiderveld) with the tile histograms of the two images of a stereo
// pair pooled, so both images are equalized by the SAME per-tile tone curves.
//
// CLAHE is local: each tile gets its own curve from its own histogram. Run on
// each camera alone, the left and right tile at the same grid position see
// slightly different content (disparity, the border of the view), get
// different curves, and the same scene point ends up with different grey
// values in the two images: exactly what stereo KLT matching does not want.
// Pooling the histograms of tile (i,j) of both images gives one curve per
// grid position that is applied to both, so identical input pixels at the
// same place give identical output; with a one-image input this is plain CLAHE.
//
// The arithmetic follows OpenCV 4.6's cv::CLAHE (clip limit
// max(int(clip * tile_pixels / 256), 1), redistribution of the clipped
// excess with the residual spread over every (256/residual)-th bin, LUT
// rounding, bilinear interpolation between tile centres, reflect-101 padding
// when the size is not a multiple of the tile grid), so for a single image
// the result equals cv::createCLAHE(clip, grid)->apply() up to the rounding
// of the fixed-point interpolation (within one grey level; checked in tests).
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "enhance/enhance_config.h"

namespace lmsckf::enhance {

/// Copies its parameters; reuses its buffers between calls, so not thread-safe.
class StereoClahe {
 public:
  explicit StereoClahe(const ClaheParams& p) : p_(p) {}

  /// Equalizes `n` (1 or 2) same-size CV_8UC1 images in[0..n) into out[0..n) (reallocated as needed) with pooled
  /// tile curves; CV_Assert on other input.
  void apply(const cv::Mat* in, cv::Mat* out, int n) { apply(in, out, n, p_.clip_limit); }
  /// The same with another clip limit for this call (Mode::kNoiseAware adapts it to the noise).
  void apply(const cv::Mat* in, cv::Mat* out, int n, double clip_limit);

 private:
  void accumulate(const cv::Mat& img, int tile_w, int tile_h);
  ClaheParams p_;
  std::vector<int> hist_;     ///< tiles_y * tiles_x * 256
  std::vector<uint8_t> lut_;  ///< same layout
  std::vector<int> xa_q_, seg_x_, seg_t1_, seg_t2_;
};

}  // namespace lmsckf::enhance
