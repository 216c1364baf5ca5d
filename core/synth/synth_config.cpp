#include "synth/synth_config.h"

#include "synth/builtin_trajectories.h"

#ifndef LMSCKF_SYNTH_TEXTURES_DIR
#define LMSCKF_SYNTH_TEXTURES_DIR ""
#endif

namespace lmsckf::synth {

std::string defaultTexturesDir() {
  return LMSCKF_SYNTH_TEXTURES_DIR;
}

SynthConfig SynthConfig::fromYaml(const ConfigNode& n) {
  SynthConfig c;
  n.read("traj_file", c.traj_file);
  n.readChoice("builtin", c.builtin, builtinTrajectoryNames());
  n.readInRange("start_s", c.start_s, 0.0, 1e6);
  n.readInRange("duration_s", c.duration_s, -1.0, 1e6);
  n.readInRange("knot_dt_s", c.knot_dt_s, 0.01, 1.0);
  n.readChoice("difficulty", c.difficulty, {"none", "easy", "medium", "difficult"});
  n.readInRange("bright_lead_s", c.bright_lead_s, 0.0, 1e6);
  n.read("seed", c.seed);
  n.read("blur", c.blur);
  n.readInRange("blur_subframes_max", c.blur_subframes_max, 1, 32);
  n.read("calib_dir", c.calib_dir);
  n.read("textures_dir", c.textures_dir);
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
}

}  // namespace lmsckf::synth
