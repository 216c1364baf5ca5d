#pragma once
// Parameters of the low-light stereo enhancer (paper Sec. 3.1: homomorphic
// filtering in the DCT domain followed by CLAHE). Defaults are the paper's
// (rH 1.6, rL 0.3, c 1.5, CLAHE clip limit 4); D0 was chosen by measurement
// (docs/enhance.md, "Choosing D0").
#include <string>

#include "common/config.h"

namespace lmsckf::enhance {

/// What the enhancer does to a pair.
enum class Mode {
  kBypass,       ///< images pass through unchanged (no copy of the pixels)
  kClahe,        ///< CLAHE only (tiles shared between the two images)
  kHomomorphic,  ///< homomorphic filter + shared 8-bit stretch, no CLAHE
  kCombined,     ///< homomorphic then CLAHE, fast implementation ("fast" is an alias)
  kReference,    ///< homomorphic then CLAHE, literal full-image DCT (slow; tests, evaluation)
  kAuto,         ///< kCombined while the pair is dark (hysteresis on mean grey), else kBypass
  kNoiseAware,   ///< combined with noise suppression, noise-adapted CLAHE clip and a per-pair decision
                 ///< (NoiseAwareParams, noise_aware_enhancer.h)
};

/// "bypass", "clahe", "homomorphic", "combined", "reference", "auto", "noise_aware".
const char* toString(Mode mode);
/// Accepts the names above and "fast" (= combined); throws ConfigError otherwise.
Mode parseMode(const std::string& name);

/// H(u,v) = (rH - rL) * (1 - exp(-c * D^2 / D0^2)) + rL, D = sqrt(u^2 + v^2)
/// with u, v the DCT coefficient indices (0 = DC) of the full image.
struct HomomorphicParams {
  double r_h = 1.6;  ///< high-frequency gain (paper: 1.6)
  double r_l = 0.3;  ///< low-frequency gain, H at DC (paper: 0.3)
  double c = 1.5;    ///< sharpness of the transition (paper: 1.5)
  double d0 = 5.0;   ///< cut-off in DCT index units (chosen by measurement, docs/enhance.md)
  /// The filtered image exp(h)-1 is stretched linearly to [0,255] between these
  /// percentiles of the two images' pooled values (robust to single hot pixels).
  double stretch_low_pct = 0.5;
  double stretch_high_pct = 99.5;
  /// > 0: after the stretch, a power law out = 255 t^gamma (gamma <= 1) lifts the pooled
  /// median of the pair to this grey level when it falls below it (tone_mapping.h says why);
  /// 0 = linear stretch only. 32 chosen by measurement (docs/enhance.md, "The 8-bit mapping").
  double median_target = 32.0;
  /// Fast path: the low-pass part is computed on a grid this many times coarser (0 = choose from D0).
  int fast_downsample = 0;
};

/// CLAHE of the pair (stereo_clahe.h).
struct ClaheParams {
  double clip_limit = 4.0;  ///< OpenCV convention: multiple of the mean bin height (paper: 4)
  int tiles_x = 8;          ///< tile grid columns
  int tiles_y = 8;          ///< tile grid rows
};

/// kAuto: enhance when the pooled mean grey of the pair drops below
/// `dark_enter_mean`; stop when it rises above `dark_leave_mean`.
struct AutoParams {
  // 30 / 45: the noise-aware tracker keeps dim frames down to mean ~30 on its
  // own, and enhancing them only adds amplified noise (docs/evaluation.md,
  // "Auto-mode thresholds").
  double dark_enter_mean = 30.0;  ///< grey levels 0-255
  double dark_leave_mean = 45.0;  ///< grey levels 0-255, >= dark_enter_mean
  int sample_step = 4;            ///< the mean is taken on every sample_step-th row and column
};

/// kNoiseAware, noise suppression before the high-emphasis branch: the pair is
/// blurred (Gaussian, sigma chosen per pair) so that the sensor noise, measured
/// with noiseSigmaGrey and taken to the log domain at the pooled median grey m
/// (sigma_L = sigma / (1 + m), the slope of ln(1 + I)), falls to
/// `target_log_noise`: a blur of sigma s px divides white noise by 2 sqrt(pi) s.
struct DenoiseParams {
  double target_log_noise = 0.04;  ///< log-domain noise the blur aims at (chosen on the TUNING family)
  double min_sigma_px = 0.5;       ///< smaller blurs are not applied
  double max_sigma_px = 3.0;       ///< cap (detail loss)
};

/// kNoiseAware, row and column banding removed before the filter (BandingRemoval,
/// noise_suppression.h): offsets from the local mean of the row / column means.
struct DestripeParams {
  int window_px = 16;  ///< half width of the local fit (rows / columns); 0 = off (chosen on the TUNING family)
  /// deviations are clipped to this x the white noise after the blur
  double clip_noise_factor = 3.0;
};

/// kNoiseAware, CLAHE clip from the noise: CLAHE's steepest tile curve has a slope
/// of about clip_limit, so clip = output_noise_target / (noise of the homomorphic
/// output), clamped to [min_clip, clahe.clip_limit].
struct NoiseClipParams {
  double output_noise_target = 8.0;  ///< grey levels (chosen on the TUNING family)
  double min_clip = 1.0;             ///< lowest clip limit used
};

/// kNoiseAware, per-pair decision. The pair is enhanced while it is dark (the
/// auto: hysteresis on the pooled mean grey) AND it carries signal above the noise:
/// sqrt(max(var - sigma^2, 0)) / sigma >= min_snr, var the pooled grey variance.
/// After enhancing, a pair whose output noise still exceeds max_output_noise is
/// passed through unchanged (enhancing it would hand the tracker noise corners).
struct DecisionParams {
  double min_snr = 0.5;            ///< dimensionless signal-to-noise ratio
  double max_output_noise = 24.0;  ///< grey levels; 0 = no output check
  /// Switching between raw and enhanced output cross-fades over this many pairs (0 = a cut). A cut changes
  /// every patch's appearance in one frame, and the tracker's appearance tests (temporal ZNCC, forward-backward)
  /// then end most tracks at once. Fades in when the pair turns enhanced, out when the light returns
  /// (not_dark); a pair without signal or too noisy when enhanced is cut to raw at once.
  int transition_frames = 0;
};

/// Options of Mode::kNoiseAware.
struct NoiseAwareParams {
  int noise_step = 8;  ///< noiseSigmaGrey sampling step (both images, input and output)
  DenoiseParams denoise;
  DestripeParams destripe;
  NoiseClipParams clip;
  DecisionParams decision;
};

/// The enhancer's parameters (YAML map `enhance` of the parameter files); a plain value copied by its users.
struct EnhanceConfig {
  Mode mode = Mode::kAuto;
  HomomorphicParams homomorphic;
  ClaheParams clahe;
  AutoParams auto_mode;
  NoiseAwareParams noise_aware;

  /// Keys: mode, homomorphic{r_h,r_l,c,d0,stretch_low_pct,stretch_high_pct,median_target,fast_downsample},
  /// clahe{clip_limit,tiles_x,tiles_y}, auto{dark_enter_mean,dark_leave_mean,sample_step},
  /// noise_aware{noise_step, denoise{target_log_noise,min_sigma_px,max_sigma_px},
  /// destripe{window_px,clip_noise_factor}, clip{output_noise_target,min_clip},
  /// decision{min_snr,max_output_noise,transition_frames}}. Defaults for absent keys; throws ConfigError naming the key
  /// for a bad or unknown one.
  static EnhanceConfig fromYaml(const ConfigNode& node);
  /// Cross-field checks (throws ConfigError naming the key).
  void validate(const std::string& source = "<EnhanceConfig>") const;
};

}  // namespace lmsckf::enhance
