#include "synth/light_profile.h"

#include <cmath>
#include <random>

#include "common/error.h"
#include "synth/random.h"

namespace lmsckf::synth {

const std::vector<std::string>& difficultyNames() {
  static const std::vector<std::string> names = {"none", "easy", "medium", "difficult", "dark"};
  return names;
}

LightPreset LightPreset::forDifficulty(const std::string& d) {
  LightPreset p;
  if (d == "none") return p;
  if (d == "easy") {
    p.base = 1.0, p.dark_share = 0.15, p.level_min = 0.12, p.level_max = 0.15;
    p.plateau_min_s = 1.5, p.plateau_max_s = 3.0, p.ramp_s = 1.0;
  } else if (d == "medium") {
    p.base = 0.9, p.dark_share = 0.30, p.level_min = 0.07, p.level_max = 0.12;
    p.plateau_min_s = 2.0, p.plateau_max_s = 4.0, p.ramp_s = 0.7;
  } else if (d == "difficult") {
    p.base = 0.8, p.dark_share = 0.45, p.level_min = 0.04, p.level_max = 0.08;
    p.plateau_min_s = 2.5, p.plateau_max_s = 5.0, p.ramp_s = 0.4;
  } else if (d == "dark") {
    // Long dark stays (a front end must keep tracking, not wait for the light)
    // entered and left slowly.
    p.base = 0.8, p.dark_share = 0.65, p.level_min = 0.03, p.level_max = 0.08;
    p.plateau_min_s = 10.0, p.plateau_max_s = 16.0, p.ramp_s = 2.5;
  } else {
    throw InputError("difficulty", "unknown preset '" + d + "' (use none, easy, medium, difficult or dark)");
  }
  return p;
}

LightProfile::LightProfile(const LightPreset& preset, double duration_s, double bright_lead_s, uint64_t seed)
    : base_(preset.base) {
  if (preset.dark_share <= 0.0) return;
  std::mt19937_64 rng(deriveSeed(seed, 0x11647));
  const double mean_len = 2.0 * preset.ramp_s + 0.5 * (preset.plateau_min_s + preset.plateau_max_s);
  const double mean_gap = mean_len * (1.0 - preset.dark_share) / preset.dark_share;
  // The first episode begins soon after the lead so that short clips see one.
  double t = bright_lead_s + uniform(rng, 0.0, 0.3) * mean_gap;
  while (t < duration_s) {
    DarkEpisode e;
    e.start_s = t;
    e.ramp_s = preset.ramp_s;
    e.plateau_s = uniform(rng, preset.plateau_min_s, preset.plateau_max_s);
    e.level = uniform(rng, preset.level_min, preset.level_max);
    episodes_.push_back(e);
    t = e.end() + uniform(rng, 0.5, 1.5) * mean_gap;
  }
}

LightProfile::LightProfile(const LightStaircase& staircase) : staircase_(staircase) {
  if (staircase_.levels.empty()) throw InputError("light.staircase", "needs at least one level");
  base_ = staircase_.levels.front();
}

double LightProfile::factor(double t_s) const {
  if (!staircase_.levels.empty()) {
    const std::vector<double>& l = staircase_.levels;
    const double steps = std::floor(std::max(t_s, 0.0) / staircase_.step_s);
    const size_t i = static_cast<size_t>(std::min(steps, static_cast<double>(l.size() - 1)));
    const double into = t_s - static_cast<double>(i) * staircase_.step_s;
    if (i == 0 || into >= staircase_.ramp_s) return l[i];
    const double w = 0.5 - 0.5 * std::cos(M_PI * into / staircase_.ramp_s);
    return std::exp(std::log(l[i - 1]) + w * (std::log(l[i]) - std::log(l[i - 1])));
  }
  const double f = 1.0;
  for (const DarkEpisode& e : episodes_) {
    if (t_s < e.start_s || t_s > e.end()) continue;
    const double t = t_s - e.start_s;
    double w;  // 1 = fully dark
    if (t < e.ramp_s) {
      w = 0.5 - 0.5 * std::cos(M_PI * t / e.ramp_s);
    } else if (t < e.ramp_s + e.plateau_s) {
      w = 1.0;
    } else {
      w = 0.5 + 0.5 * std::cos(M_PI * (t - e.ramp_s - e.plateau_s) / e.ramp_s);
    }
    // Interpolate in log space (a ramp looks linear to the eye); the plateau
    // factor is absolute (4-15 % of normal light), not relative to base.
    return base_ * std::exp(w * std::log(e.level / base_));
  }
  return base_ * f;
}

}  // namespace lmsckf::synth
