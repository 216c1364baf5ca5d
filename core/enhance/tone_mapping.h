#pragma once
// Mapping the homomorphic output g = exp(h) - 1 back to 8 bits.
//
// g has no fixed range (rL < 1 compresses the mean, rH > 1 expands local
// contrast), so it is stretched linearly, out = 255 (g - g_lo) / (g_hi - g_lo)
// clamped, between two percentiles of the values of BOTH images of the pair
// pooled together (stereo consistency: the same global tone curve for both
// cameras). Percentiles rather than min/max because a single hot or dead pixel
// would otherwise set the range of the whole frame. Percentile p is the
// nearest-rank value: sorted[round(p/100 (N-1))].
// A degenerate range (g_hi - g_lo tiny: a flat image) maps to mid-grey 128.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "enhance/homomorphic_filter.h"

namespace lmsckf::enhance {

struct Stretch {
  double g_lo = 0.0;
  double g_hi = 1.0;
  bool degenerate() const { return !(g_hi - g_lo > 1e-9 * std::max(1.0, std::abs(g_hi))); }
};

/// Exact pooled percentiles of the CV_64F images `g` (reference path).
Stretch percentileStretch(const std::vector<cv::Mat>& g, double low_pct, double high_pct);
/// CV_64F g -> CV_8UC1.
cv::Mat applyStretch(const cv::Mat& g, const Stretch& s);

/// Fast path: percentiles from the pooled code histogram, then one table
/// code -> 8 bit shared by both images (FastHomomorphic::map applies it).
Stretch stretchFromCodes(const std::vector<uint32_t>& histogram, const FastHomomorphic& f, double low_pct,
                         double high_pct);
void buildCodeLut(const FastHomomorphic& f, const Stretch& s, std::vector<uint8_t>& lut);

}  // namespace lmsckf::enhance
