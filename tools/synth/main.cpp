// lmsckf_synth: writes a synthetic low-light stereo-inertial sequence in the
// EuRoC ASL layout (see docs/synth.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/error.h"
#include "dataset/calibration.h"
#include "synth/generator.h"
#include "synth/light_profile.h"
#include "synth/synth_config.h"

namespace {

const char* kUsage =
    "usage: lmsckf_synth (--traj FILE | --builtin NAME) --out DIR [options]\n"
    "  --traj FILE        TUM trajectory (t[s] tx ty tz qx qy qz qw, body in world, z up) or EuRoC GT csv\n"
    "  --builtin NAME     demo | circle | figure8 | stopgo (default demo when no --traj)\n"
    "  --out DIR          output folder (gets DIR/mav0/...); must be empty unless --force\n"
    "  --difficulty D     none | easy | medium | difficult | dark (default medium)\n"
    "  --staircase LIST   light sweep instead of episodes: levels, e.g. 1,0.5,0.3,0.2,0.1,0.06,0.03\n"
    "  --step-s S         seconds each staircase level is held (default 6)\n"
    "  --sensor-profile P mt9v034 (tuning family) | heldout (report family): EMVA 1288 sensor model,\n"
    "                     auto-exposure with lag and gain steps, motion blur (default: legacy sensor)\n"
    "  --start S          window start, seconds after the first pose (default 0)\n"
    "  --duration S       window length in seconds (default 10; 0 = to the end of --traj)\n"
    "  --hold-still S     rest S seconds at the pose of --start, then speed up into the trajectory over\n"
    "                     --hold-ramp seconds (default 1); --duration includes both (docs/synth.md)\n"
    "  --seed N           random seed (default 1); same seed -> byte-identical output\n"
    "  --time-offset-ms X camera-IMU time offset t_d: images stamped X ms before their IMU capture time\n"
    "                     (stamp + t_d = IMU time; default 0 = stamps on IMU stamps)\n"
    "  --blur             longer exposure in the dark (auto-exposure) -> motion blur\n"
    "  --calib DIR        EuRoC folder with mav0/{cam0,cam1,imu0}/sensor.yaml (default: embedded EuRoC)\n"
    "  --textures SPEC    texture photos: folders and/or image files separated by ':'\n"
    "                     (default: the repository's tools/synth/textures)\n"
    "  --threads N        render threads (default 2)\n"
    "  --config FILE      YAML with SynthConfig fields (command-line options override it)\n"
    "  --force            replace DIR/mav0 if DIR is not empty\n";

[[noreturn]] void usageError(const std::string& what) {
  std::fprintf(stderr, "lmsckf_synth: %s\n%s", what.c_str(), kUsage);
  std::exit(2);
}

double parseDouble(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(d == d)) usageError(opt + " expects a number, got '" + v + "'");
  return d;
}

long long parseInt(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  const long long i = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0') usageError(opt + " expects an integer, got '" + v + "'");
  return i;
}

std::vector<double> parseList(const std::string& opt, const std::string& v) {
  std::vector<double> out;
  size_t begin = 0;
  while (begin <= v.size()) {
    const size_t end = std::min(v.find(',', begin), v.size());
    out.push_back(parseDouble(opt, v.substr(begin, end - begin)));
    begin = end + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using lmsckf::synth::SynthConfig;
  std::string out_dir, config_file;
  // Collect options first so that --config can be applied before the others.
  std::vector<std::pair<std::string, std::string>> opts;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--blur" || a == "--force") {
      opts.emplace_back(a, "");
      continue;
    }
    if (a.rfind("--", 0) != 0) usageError("unexpected argument '" + a + "'");
    if (i + 1 >= argc) usageError(a + " needs a value");
    opts.emplace_back(a, argv[++i]);
  }
  try {
    // The profile sets the sensor first; the YAML's keys and the options override it.
    std::string profile;
    for (const auto& [k, v] : opts)
      if (k == "--sensor-profile") profile = v;
    SynthConfig cfg = SynthConfig::fromYaml(lmsckf::ConfigNode(), profile);
    for (const auto& [k, v] : opts)
      if (k == "--config") cfg = SynthConfig::fromYaml(lmsckf::ConfigNode::loadFile(v), profile);
    bool has_traj = false, has_builtin = false;
    for (const auto& [k, v] : opts) {
      if (k == "--config" || k == "--sensor-profile") continue;
      if (k == "--traj")
        cfg.traj_file = v, has_traj = true;
      else if (k == "--builtin")
        cfg.builtin = v, cfg.traj_file.clear(), has_builtin = true;
      else if (k == "--out")
        out_dir = v;
      else if (k == "--difficulty")
        cfg.difficulty = v;
      else if (k == "--start")
        cfg.start_s = parseDouble(k, v);
      else if (k == "--duration")
        cfg.duration_s = parseDouble(k, v);
      else if (k == "--hold-still")
        cfg.hold.hold_s = parseDouble(k, v);
      else if (k == "--hold-ramp")
        cfg.hold.ramp_s = parseDouble(k, v);
      else if (k == "--time-offset-ms")
        cfg.time_offset_ms = parseDouble(k, v);
      else if (k == "--seed")
        cfg.seed = static_cast<uint64_t>(parseInt(k, v));
      else if (k == "--blur")
        cfg.blur = true;
      else if (k == "--force")
        cfg.force = true;
      else if (k == "--calib")
        cfg.calib_dir = v;
      else if (k == "--textures")
        cfg.textures_dir = v;
      else if (k == "--threads")
        cfg.threads = static_cast<int>(parseInt(k, v));
      else if (k == "--staircase")
        cfg.light.levels = parseList(k, v);
      else if (k == "--step-s")
        cfg.light.step_s = parseDouble(k, v);
      else
        usageError("unknown option '" + k + "'");
    }
    if (has_traj && has_builtin) usageError("give either --traj or --builtin, not both");
    if (out_dir.empty()) usageError("--out DIR is required");
    if (cfg.threads < 1) usageError("--threads must be >= 1");
    const std::vector<std::string>& difficulties = lmsckf::synth::difficultyNames();
    if (std::find(difficulties.begin(), difficulties.end(), cfg.difficulty) == difficulties.end())
      usageError("--difficulty must be none, easy, medium, difficult or dark");
    for (double l : cfg.light.levels)
      if (!(l > 0.0)) usageError("--staircase levels must be > 0");
    if (!(cfg.light.step_s > 0.0)) usageError("--step-s must be > 0");
    if (cfg.light.ramp_s > cfg.light.step_s) cfg.light.ramp_s = cfg.light.step_s;
    for (const std::string& w : cfg.familyWarnings()) std::fprintf(stderr, "lmsckf_synth: warning: %s\n", w.c_str());
    if (cfg.start_s < 0.0) usageError("--start must be >= 0");
    if (!cfg.calib_dir.empty()) {
      // A given calibration brings its own IMU noise densities.
      const lmsckf::ImuCalibration imu = lmsckf::loadStereoCalibration(cfg.calib_dir).imu;
      cfg.imu.gyro_noise_density = imu.gyro_noise_density;
      cfg.imu.gyro_random_walk = imu.gyro_random_walk;
      cfg.imu.acc_noise_density = imu.acc_noise_density;
      cfg.imu.acc_random_walk = imu.acc_random_walk;
    }

    const auto t0 = std::chrono::steady_clock::now();
    auto progress = [&](size_t done, size_t total) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const int width = 40;
      const int fill = static_cast<int>(width * done / std::max<size_t>(total, 1));
      const double eta = done > 0 ? el * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
      std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu frames  %.1f s  eta %.0f s ", fill,
                   "########################################", width - fill, "", done, total, el, eta);
      if (done == total) std::fputc('\n', stderr);
      std::fflush(stderr);
    };
    const lmsckf::synth::GenerateSummary s = lmsckf::synth::generate(cfg, out_dir, progress);
    if (s.procedural_textures) std::fprintf(stderr, "warning: no texture photos found, used procedural textures\n");
    std::printf(
        "wrote %s: %zu stereo frames, %zu IMU samples, %.2f s, %s, %s sensor, min clearance %.2f m, %.1f s wall\n",
        s.mav0_dir.c_str(), s.frames, s.imu_samples, s.duration_s,
        (cfg.light.levels.empty() ? std::to_string(s.episodes.size()) + " dark episodes"
                                  : "light staircase of " + std::to_string(cfg.light.levels.size()) + " levels")
            .c_str(),
        (cfg.sensor_profile.empty() ? cfg.sensor.model : cfg.sensor_profile).c_str(), s.min_clearance_m, s.wall_s);
    if (cfg.time_offset_ms != 0.0)
      std::printf("camera stamps = IMU capture time - %g ms (time offset t_d = %g ms: stamp + t_d = IMU time)\n",
                  cfg.time_offset_ms, cfg.time_offset_ms);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lmsckf_synth: error: %s\n", e.what());
    return 1;
  }
}
