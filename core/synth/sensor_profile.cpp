#include "synth/sensor_profile.h"

#include "common/error.h"

namespace lmsckf::synth {

const std::vector<std::string>& sensorProfileNames() {
  static const std::vector<std::string> names = {"mt9v034", "heldout"};
  return names;
}

const std::vector<std::string>& heldoutTextureNames() {
  static const std::vector<std::string> names = {"aero1.jpg",  "graf1.png",   "starry_night.jpg", "astronaut.png",
                                                 "camera.png", "chelsea.png", "coffee.png",       "rocket.jpg"};
  return names;
}

std::string profileFamily(const std::string& profile) {
  if (profile == "mt9v034") return "tuning";
  if (profile == "heldout") return "report";
  return "";
}

void applySensorProfile(const std::string& name, SensorConfig& s, bool& blur) {
  SensorConfig p;  // legacy defaults for the keys a profile does not set
  p.model = "emva1288";
  p.vignetting_power = 2.0;
  p.noise = true;
  p.exposure_ms = 5.0;
  if (name == "mt9v034") {
    // MT9V034-class (6 um global-shutter pixel, 10-bit ADC read as 8 bit,
    // analog gain 1-4x, linear dynamic range > 55 dB, row-wise noise
    // correction on): the constants are typical values, see docs/synth.md.
    p.target_mean_dn = 110.0;
    p.full_well_e = 10000.0;
    p.read_noise_e = 13.0;
    p.dark_current_eps = 200.0;
    p.dsnu_e = 8.0;
    p.column_fpn_e = 2.0;
    p.prnu = 0.01;
    p.row_noise_e = 3.0;
    p.adc_noise_dn = 0.3;
    p.black_level_dn = 2.0;
    p.gain = 1.0;
    // A VIO rig caps exposure (blur) and gain (noise): the auto-exposure can
    // recover 4.8x (12 ms x 2), so the dark plateaus (3-8 % light) stay dark
    // (mean grey ~15-40), as on EuRoC's difficult sequences.
    p.max_exposure_ms = 12.0;
    p.ae.enabled = true;
    p.ae.target_mean_dn = 110.0;
    p.ae.tau_s = 0.15;
    p.ae.delay_frames = 1;
    p.ae.gain_steps = {1.0, 1.5, 2.0};
    p.ae.min_exposure_ms = 0.1;
  } else if (name == "heldout") {
    // A different, noisier camera: smaller well, more read and row noise, a
    // stronger column pattern and PRNU, a warmer (darker-current) sensor, a
    // slower auto-exposure with finer gain steps, less exposure headroom.
    p.target_mean_dn = 100.0;
    p.full_well_e = 7000.0;
    p.read_noise_e = 22.0;
    p.dark_current_eps = 900.0;
    p.dsnu_e = 14.0;
    p.column_fpn_e = 6.0;
    p.prnu = 0.025;
    p.row_noise_e = 9.0;
    p.adc_noise_dn = 0.5;
    p.black_level_dn = 5.0;
    p.gain = 1.0;
    // Less headroom than the tuning camera (3.2x = 8 ms x 2): at 3-8 % light
    // the frames are darker still (mean grey ~10-25).
    p.max_exposure_ms = 8.0;
    p.ae.enabled = true;
    p.ae.target_mean_dn = 95.0;
    p.ae.tau_s = 0.35;
    p.ae.delay_frames = 2;
    p.ae.gain_steps = {1.0, 1.41, 2.0};
    p.ae.min_exposure_ms = 0.05;
  } else {
    throw ConfigError("sensor_profile: unknown profile '" + name + "' (use mt9v034 or heldout)");
  }
  s = p;
  blur = true;
}

}  // namespace lmsckf::synth
