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

/// Variance (grey levels^2) of n values.
double patchVariance(const float* v, int n);

/// ZNCC with the two patch variances (grey levels^2) it was computed from.
struct ZnccResult {
  double zncc = 0.0;
  double var_a = 0.0;
  double var_b = 0.0;
};
/// ZNCC of two patches of n floats (grey levels), with their variances; zncc = 0 when either variance is below
/// min_variance (a flat patch matches nothing).
ZnccResult znccWithVariances(const float* a, const float* b, int n, double min_variance = 1.0);

/// One patch correlated with many (the epipolar search): its sums are computed
/// once and two candidates are correlated at a time. Every result equals
/// znccWithVariances(a, b, n, min_variance) bit for bit. Copies the patch.
class ZnccTemplate {
 public:
  void set(const float* a, int n, double min_variance = 1.0);
  /// b0, b1: n values each (may be the same patch).
  void match2(const float* b0, const float* b1, ZnccResult& z0, ZnccResult& z1) const;

 private:
  std::vector<double> a2_;  ///< each value twice: one per candidate lane
  double sa_ = 0.0, saa_ = 0.0, min_variance_ = 1.0;
  int n_ = 0;
};

/// ZNCC of the derivatives of two (2r+1)^2 patches (row-major, grey levels)
/// along the unit direction (dx, dy), on the (2r-1)^2 interior pixels (central
/// differences); the buffers ga, gb hold (2r-1)^2 floats each. Along the
/// epipolar line it judges what sets the disparity: noise that differs between
/// the two images (white, row and column noise alike) does not correlate, so
/// it is about the share of the derivative's energy that is signal, whatever
/// the noise's structure, and it is low when a patch has no structure across
/// the line (an edge along it, whose position along the line the noise decides).
/// 0 for r < 2 or a flat derivative (variance below min_variance).
double directionalGradientZncc(const float* a, const float* b, int r, double dx, double dy, float* ga, float* gb,
                               double min_variance = 1e-3);

/// Variance factor of bilinear sampling at p: white noise of variance s^2 in
/// the image has variance s^2 * bilinearNoiseGain(p) in a patch sampled at p
/// (1 at integer positions, 1/4 halfway between four pixels).
double bilinearNoiseGain(const cv::Point2f& p);

/// Noise variance of a patch sampled at p, for the noise-aware tests: the
/// image's white-noise variance through the bilinear sampling, or
/// patch_noise_var (noiseVarianceFromZncc over true matches: correlated noise,
/// which sampling does not average) when that is larger.
double patchNoiseVar(double image_noise_var, const cv::Point2f& p, double patch_noise_var);

/// The noise variance, equal in both patches, that lowers a perfect match to
/// z.zncc (znccAccepts' attenuation solved for it; min(var_a, var_b) when
/// z.zncc <= 0, 0 when it is 1). Over true matches it measures the noise as
/// the ZNCC tests see it, whatever its spatial structure (the enhancer's
/// denoising blur leaves low-pass noise that noiseSigmaGrey's Laplacian misses).
double noiseVarianceFromZncc(const ZnccResult& z);

/// Noise-aware acceptance of a ZNCC: additive noise of variances noise_var_a,
/// noise_var_b lowers the correlation of a perfect match to
/// sqrt((1 - noise_var_a / var_a) (1 - noise_var_b / var_b)) (Spearman's
/// attenuation), so the threshold is scaled by that factor, but never below
/// min_factor (a patch that is mostly noise cannot be judged, nor accepted).
/// With zero noise this is zncc >= threshold.
bool znccAccepts(const ZnccResult& z, double threshold, double noise_var_a, double noise_var_b, double min_factor);

/// The tracker's appearance test of two patches: znccAccepts when
/// noise_aware (zncc_noise_aware, zncc_noise_min_factor), else zncc >= threshold.
struct ZnccGate {
  bool noise_aware = true;
  double min_factor = 0.8;
  /// a, b: n values each; noise_var_a / _b: their noise variances (grey levels^2).
  bool accepts(const float* a, const float* b, int n, double threshold, double noise_var_a, double noise_var_b) const;
};

}  // namespace lmsckf::track
