// lmsckf_synth: writes a synthetic low-light stereo-inertial sequence in the
// EuRoC ASL layout (see docs/synth.md).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "common/config.h"
#include "common/error.h"
#include "dataset/calibration.h"
#include "synth/generator.h"
#include "synth/synth_config.h"

namespace {

const char* kUsage =
    "usage: lmsckf_synth (--traj FILE | --builtin NAME) --out DIR [options]\n"
    "  --traj FILE        TUM trajectory (t[s] tx ty tz qx qy qz qw, body in world, z up) or EuRoC GT csv\n"
    "  --builtin NAME     demo | circle | figure8 (default demo when no --traj)\n"
    "  --out DIR          output folder (gets DIR/mav0/...); must be empty unless --force\n"
    "  --difficulty D     none | easy | medium | difficult (default medium)\n"
    "  --start S          window start, seconds after the first pose (default 0)\n"
    "  --duration S       window length in seconds (default 10; 0 = to the end of --traj)\n"
    "  --seed N           random seed (default 1); same seed -> byte-identical output\n"
    "  --blur             longer exposure in the dark (auto-exposure) -> motion blur\n"
    "  --calib DIR        EuRoC folder with mav0/{cam0,cam1,imu0}/sensor.yaml (default: embedded EuRoC)\n"
    "  --textures DIR     texture photos (default: the repository's tools/synth/textures)\n"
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
    SynthConfig cfg;
    for (const auto& [k, v] : opts)
      if (k == "--config") cfg = SynthConfig::fromYaml(lmsckf::ConfigNode::loadFile(v));
    bool has_traj = false, has_builtin = false;
    for (const auto& [k, v] : opts) {
      if (k == "--config") continue;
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
      else
        usageError("unknown option '" + k + "'");
    }
    if (has_traj && has_builtin) usageError("give either --traj or --builtin, not both");
    if (out_dir.empty()) usageError("--out DIR is required");
    if (cfg.threads < 1) usageError("--threads must be >= 1");
    if (cfg.difficulty != "none" && cfg.difficulty != "easy" && cfg.difficulty != "medium" &&
        cfg.difficulty != "difficult")
      usageError("--difficulty must be none, easy, medium or difficult");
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
        "wrote %s: %zu stereo frames, %zu IMU samples, %.2f s, %zu dark episodes, min clearance %.2f m, "
        "%.1f s wall\n",
        s.mav0_dir.c_str(), s.frames, s.imu_samples, s.duration_s, s.episodes.size(), s.min_clearance_m, s.wall_s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lmsckf_synth: error: %s\n", e.what());
    return 1;
  }
}
