#pragma once
// Global illumination over time: bright, with dark episodes (smooth ramp
// down, plateau, ramp up) whose share of time and depth follow a difficulty
// preset, like EuRoC's easy / medium / difficult levels (plus `dark`: long
// plateaus down to 3 %); or a staircase of levels for a light sweep.
#include <cstdint>
#include <string>
#include <vector>

namespace lmsckf::synth {

/// How often and how deep the dark episodes go (illumination factors: 1 = normal light).
struct LightPreset {
  double base = 1.0;                                ///< factor outside the episodes
  double dark_share = 0.0;                          ///< fraction of the time inside episodes (ramps included)
  double level_min = 0.1, level_max = 0.15;         ///< plateau factor range
  double plateau_min_s = 2.0, plateau_max_s = 4.0;  ///< plateau duration range, s
  double ramp_s = 0.8;                              ///< duration of each ramp, s
  /// The preset of one of difficultyNames(); throws InputError for another name.
  static LightPreset forDifficulty(const std::string& difficulty);
};

/// none, easy, medium, difficult, dark.
const std::vector<std::string>& difficultyNames();

/// A light sweep: level i (factor) held from i * step_s to (i + 1) * step_s,
/// the last level to the end; each step begins with a ramp of ramp_s (cosine
/// in log-light) from the previous level.
struct LightStaircase {
  std::vector<double> levels;  ///< empty: no staircase (the difficulty preset applies)
  double step_s = 6.0;         ///< duration of each level, s
  double ramp_s = 0.5;         ///< s
};

/// One dark episode (times in s of trajectory time).
struct DarkEpisode {
  double start_s = 0.0;  ///< ramp-down begins
  double ramp_s = 0.0;   ///< duration of each of the two ramps
  double plateau_s = 0.0;
  double level = 1.0;  ///< factor on the plateau
  /// End of the ramp-up.
  double end() const { return start_s + 2.0 * ramp_s + plateau_s; }
};

/// The illumination factor over trajectory time (s); a plain value, fixed at construction.
class LightProfile {
 public:
  /// Constant normal light (factor 1).
  LightProfile() = default;
  /// Episodes over [0, duration_s] (s), none before `bright_lead_s` (initialization); deterministic per `seed`.
  LightProfile(const LightPreset& preset, double duration_s, double bright_lead_s, uint64_t seed);
  /// A staircase (no episodes); base() is its first level. Throws InputError without levels.
  explicit LightProfile(const LightStaircase& staircase);
  /// Illumination factor at t_s (1 = normal light).
  double factor(double t_s) const;
  const std::vector<DarkEpisode>& episodes() const { return episodes_; }  ///< in time order
  double base() const { return base_; }                                   ///< factor outside the episodes

 private:
  double base_ = 1.0;
  std::vector<DarkEpisode> episodes_;
  LightStaircase staircase_;
};

}  // namespace lmsckf::synth
