#include "enhance/enhance_config.h"

namespace lmsckf::enhance {

const char* toString(Mode mode) {
  switch (mode) {
    case Mode::kBypass:
      return "bypass";
    case Mode::kClahe:
      return "clahe";
    case Mode::kHomomorphic:
      return "homomorphic";
    case Mode::kCombined:
      return "combined";
    case Mode::kReference:
      return "reference";
    case Mode::kAuto:
      return "auto";
    case Mode::kNoiseAware:
      return "noise_aware";
  }
  return "?";
}

Mode parseMode(const std::string& name) {
  if (name == "bypass") return Mode::kBypass;
  if (name == "clahe") return Mode::kClahe;
  if (name == "homomorphic") return Mode::kHomomorphic;
  if (name == "combined" || name == "fast") return Mode::kCombined;
  if (name == "reference") return Mode::kReference;
  if (name == "auto") return Mode::kAuto;
  if (name == "noise_aware") return Mode::kNoiseAware;
  throw ConfigError(
      "mode: must be one of {reference, fast, combined, homomorphic, clahe, bypass, auto, noise_aware}, got '" + name +
      "'");
}

EnhanceConfig EnhanceConfig::fromYaml(const ConfigNode& node) {
  EnhanceConfig cfg;
  std::string mode = toString(cfg.mode);
  node.readChoice("mode", mode,
                  {"reference", "fast", "combined", "homomorphic", "clahe", "bypass", "auto", "noise_aware"});
  cfg.mode = parseMode(mode);

  const ConfigNode h = node.child("homomorphic");
  HomomorphicParams& hp = cfg.homomorphic;
  h.readInRange("r_h", hp.r_h, 0.0, 10.0);
  h.readInRange("r_l", hp.r_l, 0.0, 10.0);
  h.readInRange("c", hp.c, 1e-3, 100.0);
  h.readInRange("d0", hp.d0, 0.5, 10000.0);
  h.readInRange("stretch_low_pct", hp.stretch_low_pct, 0.0, 100.0);
  h.readInRange("stretch_high_pct", hp.stretch_high_pct, 0.0, 100.0);
  h.readInRange("median_target", hp.median_target, 0.0, 254.0);
  h.readInRange("fast_downsample", hp.fast_downsample, 0, 16);
  h.finish();

  const ConfigNode c = node.child("clahe");
  c.readInRange("clip_limit", cfg.clahe.clip_limit, 0.0, 256.0);
  c.readInRange("tiles_x", cfg.clahe.tiles_x, 1, 64);
  c.readInRange("tiles_y", cfg.clahe.tiles_y, 1, 64);
  c.finish();

  const ConfigNode a = node.child("auto");
  a.readInRange("dark_enter_mean", cfg.auto_mode.dark_enter_mean, 0.0, 255.0);
  a.readInRange("dark_leave_mean", cfg.auto_mode.dark_leave_mean, 0.0, 255.0);
  a.readInRange("sample_step", cfg.auto_mode.sample_step, 1, 64);
  a.finish();

  const ConfigNode na = node.child("noise_aware");
  NoiseAwareParams& np = cfg.noise_aware;
  na.readInRange("noise_step", np.noise_step, 1, 64);
  const ConfigNode dn = na.child("denoise");
  dn.readInRange("target_log_noise", np.denoise.target_log_noise, 1e-4, 10.0);
  dn.readInRange("min_sigma_px", np.denoise.min_sigma_px, 0.0, 4.0);
  dn.readInRange("max_sigma_px", np.denoise.max_sigma_px, 0.0, 4.0);
  dn.finish();
  const ConfigNode ds = na.child("destripe");
  ds.readInRange("window_px", np.destripe.window_px, 0, 1000);
  ds.readInRange("clip_noise_factor", np.destripe.clip_noise_factor, 0.1, 100.0);
  ds.finish();
  const ConfigNode cl = na.child("clip");
  cl.readInRange("output_noise_target", np.clip.output_noise_target, 0.1, 255.0);
  cl.readInRange("min_clip", np.clip.min_clip, 0.0, 256.0);
  cl.finish();
  const ConfigNode de = na.child("decision");
  de.readInRange("min_snr", np.decision.min_snr, 0.0, 1000.0);
  de.readInRange("max_output_noise", np.decision.max_output_noise, 0.0, 255.0);
  de.readInRange("transition_frames", np.decision.transition_frames, 0, 100);
  de.finish();
  na.finish();

  node.finish();
  if (np.denoise.max_sigma_px < np.denoise.min_sigma_px) dn.fail("max_sigma_px", "must be >= min_sigma_px");
  if (np.clip.min_clip > cfg.clahe.clip_limit) cl.fail("min_clip", "must be <= clahe.clip_limit");
  if (cfg.homomorphic.stretch_low_pct >= cfg.homomorphic.stretch_high_pct)
    h.fail("stretch_high_pct", "must be greater than stretch_low_pct");
  if (cfg.auto_mode.dark_leave_mean < cfg.auto_mode.dark_enter_mean)
    a.fail("dark_leave_mean", "must be >= dark_enter_mean (hysteresis)");
  return cfg;
}

void EnhanceConfig::validate(const std::string& source) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw ConfigError(source + ": " + key + ": " + what);
  };
  if (!(homomorphic.d0 > 0)) bad("homomorphic.d0", "must be > 0");
  if (!(homomorphic.c > 0)) bad("homomorphic.c", "must be > 0");
  if (!(homomorphic.r_h >= 0) || !(homomorphic.r_l >= 0)) bad("homomorphic.r_h", "gains must be >= 0");
  if (!(homomorphic.stretch_low_pct >= 0 && homomorphic.stretch_high_pct <= 100 &&
        homomorphic.stretch_low_pct < homomorphic.stretch_high_pct))
    bad("homomorphic.stretch_high_pct", "need 0 <= stretch_low_pct < stretch_high_pct <= 100");
  if (!(homomorphic.median_target >= 0 && homomorphic.median_target <= 254))
    bad("homomorphic.median_target", "must be in [0, 254] (0 = off)");
  if (homomorphic.fast_downsample < 0 || homomorphic.fast_downsample > 16)
    bad("homomorphic.fast_downsample", "must be in [0, 16]");
  if (!(clahe.clip_limit >= 0)) bad("clahe.clip_limit", "must be >= 0");
  if (clahe.tiles_x < 1 || clahe.tiles_y < 1) bad("clahe.tiles_x", "tile grid must be at least 1x1");
  if (auto_mode.dark_leave_mean < auto_mode.dark_enter_mean)
    bad("auto.dark_leave_mean", "must be >= dark_enter_mean (hysteresis)");
  if (auto_mode.sample_step < 1) bad("auto.sample_step", "must be >= 1");
  const NoiseAwareParams& np = noise_aware;
  if (np.noise_step < 1) bad("noise_aware.noise_step", "must be >= 1");
  if (!(np.denoise.target_log_noise > 0)) bad("noise_aware.denoise.target_log_noise", "must be > 0");
  if (!(np.denoise.min_sigma_px >= 0 && np.denoise.max_sigma_px <= 4 &&
        np.denoise.min_sigma_px <= np.denoise.max_sigma_px))
    bad("noise_aware.denoise.max_sigma_px", "need 0 <= min_sigma_px <= max_sigma_px <= 4");
  if (!(np.clip.output_noise_target > 0)) bad("noise_aware.clip.output_noise_target", "must be > 0");
  if (!(np.clip.min_clip >= 0 && np.clip.min_clip <= clahe.clip_limit))
    bad("noise_aware.clip.min_clip", "must be in [0, clahe.clip_limit]");
  if (!(np.decision.min_snr >= 0)) bad("noise_aware.decision.min_snr", "must be >= 0");
  if (!(np.decision.max_output_noise >= 0)) bad("noise_aware.decision.max_output_noise", "must be >= 0 (0 = off)");
  if (!(np.destripe.window_px >= 0)) bad("noise_aware.destripe.window_px", "must be >= 0 (0 = off)");
  if (!(np.destripe.clip_noise_factor > 0)) bad("noise_aware.destripe.clip_noise_factor", "must be > 0");
}

}  // namespace lmsckf::enhance
