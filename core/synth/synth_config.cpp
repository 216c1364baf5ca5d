#include "synth/synth_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "synth/builtin_trajectories.h"
#include "synth/sensor_profile.h"
#include "synth/texture.h"

#ifndef LMSCKF_SYNTH_TEXTURES_DIR
#define LMSCKF_SYNTH_TEXTURES_DIR ""
#endif

namespace lmsckf::synth {

std::string defaultTexturesDir() {
  return LMSCKF_SYNTH_TEXTURES_DIR;
}

SynthConfig SynthConfig::fromYaml(const ConfigNode& n, const std::string& profile) {
  SynthConfig c;
  n.read("sensor_profile", c.sensor_profile);
  if (!profile.empty()) c.sensor_profile = profile;
  if (!c.sensor_profile.empty()) {
    if (std::find(sensorProfileNames().begin(), sensorProfileNames().end(), c.sensor_profile) ==
        sensorProfileNames().end())
      n.fail("sensor_profile", "unknown profile '" + c.sensor_profile + "' (use mt9v034 or heldout)");
    applySensorProfile(c.sensor_profile, c.sensor, c.blur);
  }
  n.read("traj_file", c.traj_file);
  n.readChoice("builtin", c.builtin, builtinTrajectoryNames());
  n.readInRange("start_s", c.start_s, 0.0, 1e6);
  n.readInRange("duration_s", c.duration_s, -1.0, 1e6);
  n.readInRange("knot_dt_s", c.knot_dt_s, 0.01, 1.0);
  n.readInRange("hold_still_s", c.hold.hold_s, 0.0, 600.0);
  n.readInRange("hold_ramp_s", c.hold.ramp_s, 0.1, 10.0);
  n.readInRange("time_offset_ms", c.time_offset_ms, -100.0, 100.0);
  n.readChoice("difficulty", c.difficulty, difficultyNames());
  const ConfigNode li = n.child("light");
  li.read("staircase", c.light.levels);
  for (double l : c.light.levels)
    if (!(l > 0.0 && l <= 10.0)) li.fail("staircase", "levels must be in (0, 10], got " + std::to_string(l));
  li.readInRange("step_s", c.light.step_s, 0.05, 1e6);
  li.readInRange("ramp_s", c.light.ramp_s, 0.0, 1e6);
  if (c.light.ramp_s > c.light.step_s) li.fail("ramp_s", "must not exceed step_s");
  li.finish();
  n.readInRange("bright_lead_s", c.bright_lead_s, 0.0, 1e6);
  n.read("seed", c.seed);
  n.read("blur", c.blur);
  n.readInRange("blur_subframes_max", c.blur_subframes_max, 1, 32);
  n.read("calib_dir", c.calib_dir);
  n.read("textures_dir", c.textures_dir);
  n.readInRange("texture_smoothing_texels", c.texture_smoothing_texels, 0.0, 64.0);
  n.readInRange("threads", c.threads, 1, 256);
  n.read("force", c.force);
  n.readInRange("png_compression", c.png_compression, 0, 9);

  const ConfigNode imu = n.child("imu");
  imu.read("noise", c.imu.noise);
  imu.read("biases", c.imu.biases);
  imu.readInRange("gyro_noise_density", c.imu.gyro_noise_density, 0.0, 1.0);
  imu.readInRange("gyro_random_walk", c.imu.gyro_random_walk, 0.0, 1.0);
  imu.readInRange("acc_noise_density", c.imu.acc_noise_density, 0.0, 10.0);
  imu.readInRange("acc_random_walk", c.imu.acc_random_walk, 0.0, 10.0);
  imu.readInRange("gyro_bias_min_radps", c.imu.gyro_bias_min_radps, 0.0, 1.0);
  imu.readInRange("gyro_bias_max_radps", c.imu.gyro_bias_max_radps, 0.0, 1.0);
  imu.readInRange("acc_bias_min_mps2", c.imu.acc_bias_min_mps2, 0.0, 5.0);
  imu.readInRange("acc_bias_max_mps2", c.imu.acc_bias_max_mps2, 0.0, 5.0);
  imu.finish();

  const ConfigNode sc = n.child("scene");
  sc.readInRange("wall_margin_m", c.scene.wall_margin_m, 0.3, 50.0);
  sc.readInRange("floor_margin_m", c.scene.floor_margin_m, 0.1, 50.0);
  sc.readInRange("ceiling_margin_m", c.scene.ceiling_margin_m, 0.1, 50.0);
  sc.readInRange("min_room_size_m", c.scene.min_room_size_m, 1.0, 200.0);
  sc.readInRange("objects", c.scene.objects, 0, 500);
  sc.readInRange("posters", c.scene.posters, 0, 500);
  sc.readInRange("clearance_m", c.scene.clearance_m, 0.05, 10.0);
  sc.readInRange("ambient", c.scene.ambient, 0.0, 10.0);
  sc.readInRange("light_spacing_m", c.scene.light_spacing_m, 0.5, 100.0);
  sc.finish();

  const ConfigNode se = n.child("sensor");
  se.readChoice("model", c.sensor.model, {"legacy", "emva1288"});
  // Keys the legacy model ignores: an error, not a silent no-op.
  if (!c.sensor.isEmva())
    for (const char* k : {"dark_current_eps", "dsnu_e", "column_fpn_e", "prnu", "row_noise_e", "adc_noise_dn", "ae"})
      if (se.has(k)) se.fail(k, "is used only by sensor.model emva1288 (or a sensor_profile)");
  se.readInRange("dark_current_eps", c.sensor.dark_current_eps, 0.0, 1e6);
  se.readInRange("dsnu_e", c.sensor.dsnu_e, 0.0, 1e4);
  se.readInRange("column_fpn_e", c.sensor.column_fpn_e, 0.0, 1e4);
  se.readInRange("prnu", c.sensor.prnu, 0.0, 0.5);
  se.readInRange("row_noise_e", c.sensor.row_noise_e, 0.0, 1e4);
  se.readInRange("adc_noise_dn", c.sensor.adc_noise_dn, 0.0, 50.0);
  const ConfigNode ae = se.child("ae");
  ae.read("enabled", c.sensor.ae.enabled);
  ae.readInRange("target_mean_dn", c.sensor.ae.target_mean_dn, 5.0, 250.0);
  ae.readInRange("tau_s", c.sensor.ae.tau_s, 0.0, 100.0);
  ae.readInRange("delay_frames", c.sensor.ae.delay_frames, 1, 100);
  ae.read("gain_steps", c.sensor.ae.gain_steps);
  if (c.sensor.ae.gain_steps.empty()) ae.fail("gain_steps", "needs at least one gain");
  for (size_t i = 0; i < c.sensor.ae.gain_steps.size(); ++i) {
    const double g = c.sensor.ae.gain_steps[i];
    if (!(g >= 0.1 && g <= 64.0)) ae.fail("gain_steps", "gains must be in [0.1, 64], got " + std::to_string(g));
    if (i > 0 && !(g > c.sensor.ae.gain_steps[i - 1])) ae.fail("gain_steps", "must be strictly ascending");
  }
  ae.readInRange("min_exposure_ms", c.sensor.ae.min_exposure_ms, 0.001, 1000.0);
  ae.finish();
  se.readInRange("target_mean_dn", c.sensor.target_mean_dn, 1.0, 250.0);
  se.readInRange("full_well_e", c.sensor.full_well_e, 100.0, 1e6);
  se.readInRange("read_noise_e", c.sensor.read_noise_e, 0.0, 1000.0);
  se.readInRange("gain", c.sensor.gain, 0.01, 100.0);
  se.readInRange("black_level_dn", c.sensor.black_level_dn, 0.0, 64.0);
  se.readInRange("exposure_ms", c.sensor.exposure_ms, 0.01, 1000.0);
  se.readInRange("max_exposure_ms", c.sensor.max_exposure_ms, 0.01, 1000.0);
  se.readInRange("vignetting_power", c.sensor.vignetting_power, 0.0, 8.0);
  se.read("noise", c.sensor.noise);
  se.finish();

  n.finish();
  c.validate();
  return c;
}

void SynthConfig::validate() const {
  if (imu.gyro_bias_min_radps > imu.gyro_bias_max_radps) throw ConfigError("imu.gyro_bias_min_radps > max");
  if (imu.acc_bias_min_mps2 > imu.acc_bias_max_mps2) throw ConfigError("imu.acc_bias_min_mps2 > max");
  if (sensor.max_exposure_ms < sensor.exposure_ms) throw ConfigError("sensor.max_exposure_ms < exposure_ms");
  if (threads < 1) throw ConfigError("threads must be >= 1");
  if (hold.hold_s > 0.0 && !(duration_s > hold.joinTime()))
    throw ConfigError("duration_s must exceed hold_still_s + hold_ramp_s (" + std::to_string(hold.joinTime()) +
                      " s), got " + std::to_string(duration_s));
  if (hold.hold_s > 0.0 && !(hold.ramp_s >= 0.1)) throw ConfigError("hold_ramp_s must be >= 0.1");
  if (!(std::abs(time_offset_ms) <= 100.0))
    throw ConfigError("time_offset_ms must be in [-100, 100], got " + std::to_string(time_offset_ms));
  if (std::find(difficultyNames().begin(), difficultyNames().end(), difficulty) == difficultyNames().end())
    throw ConfigError("difficulty: unknown preset '" + difficulty + "' (use none, easy, medium, difficult or dark)");
  if (sensor.model != "legacy" && sensor.model != "emva1288")
    throw ConfigError("sensor.model: unknown model '" + sensor.model + "' (use legacy or emva1288)");
  if (sensor.isEmva()) {
    if (sensor.ae.gain_steps.empty()) throw ConfigError("sensor.ae.gain_steps needs at least one gain");
    if (sensor.ae.min_exposure_ms > sensor.max_exposure_ms)
      throw ConfigError("sensor.ae.min_exposure_ms > sensor.max_exposure_ms");
  }
  for (double l : light.levels)
    if (!(l > 0.0)) throw ConfigError("light.staircase: levels must be > 0");
  if (!light.levels.empty() && !(light.step_s > 0.0)) throw ConfigError("light.step_s must be > 0");
}

std::vector<std::string> SynthConfig::familyWarnings() const {
  std::vector<std::string> w;
  const std::string family = profileFamily(sensor_profile);
  if (family.empty()) return w;
  const std::vector<std::string>& held = heldoutTextureNames();
  size_t n_held = 0, n_other = 0;
  for (const std::string& f : textureFiles(textures_dir.empty() ? defaultTexturesDir() : textures_dir)) {
    const std::string name = std::filesystem::path(f).filename().string();
    (std::find(held.begin(), held.end(), name) != held.end() ? n_held : n_other)++;
  }
  if (family == "report") {
    if (seed < 1000)
      w.push_back("sensor_profile heldout (report family) with seed " + std::to_string(seed) +
                  " < 1000: seeds 1-999 belong to the tuning family");
    if (n_held == 0) w.push_back("sensor_profile heldout (report family) without any held-out photograph (--textures)");
    if (n_other > 0)
      w.push_back("sensor_profile heldout (report family) with " + std::to_string(n_other) +
                  " texture(s) that are not held-out photographs (use --textures with only " +
                  "../shared/data/textures/{opencv,skimage}/{aero1,graf1,starry_night,astronaut,camera,chelsea,coffee,"
                  "rocket})");
  } else {
    if (seed >= 1000)
      w.push_back("sensor_profile mt9v034 (tuning family) with seed " + std::to_string(seed) +
                  " >= 1000: seeds >= 1000 belong to the report family");
    if (n_held > 0)
      w.push_back("sensor_profile mt9v034 (tuning family) with " + std::to_string(n_held) +
                  " held-out photograph(s): tune on the repository's textures only");
  }
  return w;
}

}  // namespace lmsckf::synth
