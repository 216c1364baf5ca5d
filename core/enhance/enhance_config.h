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
};

/// "bypass", "clahe", "homomorphic", "combined", "reference", "auto".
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

struct ClaheParams {
  double clip_limit = 4.0;  ///< OpenCV convention: multiple of the mean bin height (paper: 4)
  int tiles_x = 8;
  int tiles_y = 8;
};

/// kAuto: enhance when the pooled mean grey of the pair drops below
/// `dark_enter_mean`; stop when it rises above `dark_leave_mean`.
struct AutoParams {
  // 30 / 45 (were 50 / 70): the noise-aware tracker keeps dim frames down to
  // mean ~30 on its own, and enhancing them only adds amplified noise
  // (docs/evaluation.md, "Auto-mode thresholds").
  double dark_enter_mean = 30.0;
  double dark_leave_mean = 45.0;
  int sample_step = 4;  ///< the mean is taken on every sample_step-th row and column
};

struct EnhanceConfig {
  Mode mode = Mode::kAuto;
  HomomorphicParams homomorphic;
  ClaheParams clahe;
  AutoParams auto_mode;

  /// Keys: mode, homomorphic{r_h,r_l,c,d0,stretch_low_pct,stretch_high_pct,median_target,fast_downsample},
  /// clahe{clip_limit,tiles_x,tiles_y}, auto{dark_enter_mean,dark_leave_mean,sample_step}.
  static EnhanceConfig fromYaml(const ConfigNode& node);
  /// Cross-field checks (throws ConfigError naming the key).
  void validate(const std::string& source = "<EnhanceConfig>") const;
};

}  // namespace lmsckf::enhance
