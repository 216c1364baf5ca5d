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
  throw ConfigError("mode: must be one of {reference, fast, combined, homomorphic, clahe, bypass, auto}, got '" + name +
                    "'");
}

EnhanceConfig EnhanceConfig::fromYaml(const ConfigNode& node) {
  EnhanceConfig cfg;
  std::string mode = toString(cfg.mode);
  node.readChoice("mode", mode, {"reference", "fast", "combined", "homomorphic", "clahe", "bypass", "auto"});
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

  node.finish();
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
}

}  // namespace lmsckf::enhance
