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
//
// Optional lift (HomomorphicParams::median_target > 0): out = 255 t^gamma with
// t = (g - g_lo) / (g_hi - g_lo) clamped to [0, 1], gamma chosen so that the
// pooled median of g lands on median_target (gamma = ln(target/255) / ln(t_med),
// clamped to [kMinGamma, 1]: it only ever brightens). Why: on a dark frame with
// a few bright lights (memorial: windows, skylight) g_hi is set by the lights,
// and because rH > 1 raises local contrast in the log domain, the lights end up
// far above the rest in g = exp(h) - 1: the linear stretch puts most of the
// frame into the lowest few grey levels, where CLAHE's clip limit and the fixed
// FAST threshold cannot recover it. In the log domain a power law is a scale,
// g^gamma ~ exp(gamma h): it multiplies H of eq. (4) by one constant (rH/rL and
// the cut-off unchanged), i.e. it fixes the overall gain of the filter that the
// paper leaves open, by a measurable criterion. Applied to the pooled
// statistics of both images, like the stretch (stereo consistency).
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "enhance/homomorphic_filter.h"

namespace lmsckf::enhance {

/// Lower bound of the lift's gamma (a median at or below g_lo would need gamma -> 0).
constexpr double kMinGamma = 0.1;

/// The 8-bit mapping of one pair: t = (g - g_lo) / (g_hi - g_lo) clamped to [0, 1], out = 255 t^gamma.
struct Stretch {
  double g_lo = 0.0;   ///< g mapped to 0
  double g_hi = 1.0;   ///< g mapped to 255
  double gamma = 1.0;  ///< out = 255 t^gamma; 1 = the plain linear stretch
  /// A range too small to stretch: every pixel maps to 128.
  bool degenerate() const { return !(g_hi - g_lo > 1e-9 * std::max(1.0, std::abs(g_hi))); }
};

/// gamma that maps g_median onto `median_target` (0 = off -> 1), clamped to [kMinGamma, 1].
double liftGamma(const Stretch& s, double g_median, double median_target);

/// Exact pooled percentiles (and, with median_target > 0, the median for the lift)
/// of the CV_64F images `g` (reference path).
Stretch percentileStretch(const std::vector<cv::Mat>& g, double low_pct, double high_pct, double median_target = 0.0);
/// CV_64F g -> a new CV_8UC1 image, rounded.
cv::Mat applyStretch(const cv::Mat& g, const Stretch& s);

/// Fast path: percentiles from the pooled code histogram, then one table
/// code -> 8 bit shared by both images (FastHomomorphic::map applies it).
Stretch stretchFromCodes(const std::vector<uint32_t>& histogram, const FastHomomorphic& f, double low_pct,
                         double high_pct, double median_target = 0.0);
/// The table code -> 8 bit of `s` over f's code grid, into `lut` (resized to FastHomomorphic::kCodes).
void buildCodeLut(const FastHomomorphic& f, const Stretch& s, std::vector<uint8_t>& lut);

}  // namespace lmsckf::enhance
