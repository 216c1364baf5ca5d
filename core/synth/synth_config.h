#pragma once
// Everything that defines a synthetic sequence. Defaults make a 10 s "demo"
// clip with the real EuRoC calibration and medium difficulty.
#include <cstdint>
#include <string>
#include <vector>

#include "common/config.h"
#include "synth/hold_still.h"
#include "synth/imu_synth.h"
#include "synth/light_profile.h"
#include "synth/renderer.h"
#include "synth/scene.h"
#include "synth/sensor_model.h"

namespace lmsckf::synth {

/// A plain value; fromYaml + validate() give a checked one.
struct SynthConfig {
  // Motion: a TUM file (t[s] tx ty tz qx qy qz qw) or EuRoC ground-truth CSV, else a builtin.
  std::string traj_file;         ///< empty: use `builtin`
  std::string builtin = "demo";  ///< demo | circle | figure8
  double start_s = 0.0;          ///< window start, seconds after the trajectory's first pose
  double duration_s = 10.0;      ///< window length (<= 0: to the end of the file)
  double knot_dt_s = 0.1;        ///< spline knot spacing (smoothing of a real trajectory)
  /// YAML `hold_still_s`, `hold_ramp_s`: the body first rests at the pose of `start_s`, then speeds up into the
  /// trajectory (hold_still.h); `duration_s` includes the hold and the ramp. A light preset's episodes move
  /// with the motion (their lead grows by hold + ramp), so the clip from `start_s + hold_ramp_s / 2` of
  /// length `duration_s - hold_still_s - hold_ramp_s` sees the same light on the same motion.
  HoldStill hold;
  /// Camera-IMU time offset t_d (ms): a frame exposed at IMU time t is stamped t - t_d, so that
  /// stamp + t_d = IMU time (the MSCKF's convention, `msckf.time_offset`). 0: stamps on IMU stamps, as EuRoC.
  double time_offset_ms = 0.0;

  std::string difficulty = "medium";  ///< none | easy | medium | difficult | dark
  LightStaircase light;               ///< `light:` map; a non-empty staircase replaces the difficulty's episodes
  double bright_lead_s = 2.0;         ///< no dark episode before this time (filter initialization)
  uint64_t seed = 1;           ///< every random choice derives from it (sensor_profile.h: tuning < 1000 <= report)
  bool blur = false;           ///< longer exposure (auto-exposure) in the dark -> motion blur
  int blur_subframes_max = 6;  ///< renders averaged over the longest exposure

  std::string calib_dir;     ///< EuRoC folder (or mav0) with sensor.yaml files; empty = embedded EuRoC
  std::string textures_dir;  ///< photos: folders and/or image files separated by ':'; empty = tools/synth/textures
  /// Gaussian low-pass of every photograph (sigma in texels; a texture is 512 texels across `scene` face
  /// scale, 2 m by default: 1 texel ~ 4 mm): a scene of smooth surfaces with few corners. 0 = the photos as they are.
  double texture_smoothing_texels = 0.0;
  int threads = 2;          ///< render threads
  bool force = false;       ///< allow writing into a non-empty output folder (replaces its mav0)
  int png_compression = 1;  ///< 0..9 (1: fast, about 1.4x larger than 9)

  /// "" (the `sensor` keys alone) | mt9v034 | heldout: sets every `sensor` key and `blur`
  /// first; keys given beside it override the profile's values.
  std::string sensor_profile;

  ImuNoiseConfig imu;   ///< YAML map `imu`
  SceneConfig scene;    ///< YAML map `scene`
  SensorConfig sensor;  ///< YAML map `sensor`

  /// Reads every field above (nested maps `light`, `imu`, `scene`, `sensor`,
  /// `sensor.ae`); unknown keys are errors. A non-empty `profile` replaces the
  /// YAML's `sensor_profile` (the command line's --sensor-profile).
  static SynthConfig fromYaml(const ConfigNode& node, const std::string& profile = "");
  /// Throws ConfigError for inconsistent values.
  void validate() const;
  /// Breaches of the family rule (sensor_profile.h): held-out profile with a
  /// tuning seed or the repository's textures, tuning profile with a held-out
  /// seed or photograph. Empty when none (or no profile).
  std::vector<std::string> familyWarnings() const;
};

/// The repository's texture folder compiled into the library (tools/synth/textures).
std::string defaultTexturesDir();

}  // namespace lmsckf::synth
