#include "synth/generator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "common/error.h"
#include "dataset/ground_truth.h"
#include "synth/builtin_trajectories.h"
#include "synth/hold_still.h"
#include "synth/random.h"

namespace lmsckf::synth {
namespace fs = std::filesystem;

namespace {

constexpr int64_t kImuStepNs = 5'000'000;                 // 200 Hz
constexpr int kImuPerFrame = 10;                          // 20 Hz cameras on every 10th IMU stamp
constexpr int64_t kBuiltinEpochNs = 1403715273262142976;  // EuRoC-like epoch for builtins

std::vector<GroundTruthSample> loadTrajectory(const SynthConfig& cfg, std::string& source) {
  if (cfg.traj_file.empty()) {
    source = "--builtin " + cfg.builtin;
    const double len = cfg.start_s + std::max(cfg.duration_s, 1.0) + 1.5;
    return builtinTrajectory(cfg.builtin, len, kBuiltinEpochNs);
  }
  source = cfg.traj_file;
  std::ifstream probe(cfg.traj_file);
  if (!probe) throw InputError(cfg.traj_file, "cannot open the trajectory file");
  GroundTruth gt = loadGroundTruth(cfg.traj_file);
  if (gt.samples.size() < 20) throw InputError(cfg.traj_file, "trajectory has fewer than 20 poses");
  return std::move(gt.samples);
}

}  // namespace

SyntheticWorld::SyntheticWorld(const SynthConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  calib_ = cfg_.calib_dir.empty() ? eurocDefaultCalibration() : loadStereoCalibration(cfg_.calib_dir);

  std::string source;
  std::vector<GroundTruthSample> samples = loadTrajectory(cfg_, source);
  // Held still first: the motion is resampled with a rest of kHoldPreS before the window, which then
  // starts kHoldPreS after the new samples' first one (the spline's ends need that margin).
  constexpr double kHoldPreS = 1.0;
  const bool held = cfg_.hold.hold_s > 0.0;
  if (held)
    samples =
        holdStillSamples(samples, cfg_.start_s, cfg_.duration_s + 1.0, kHoldPreS, cfg_.hold, cfg_.knot_dt_s, source);
  const double start_s = held ? kHoldPreS : cfg_.start_s;
  const int64_t first_ns = samples.front().t_ns, last_ns = samples.back().t_ns;
  const double span_s = static_cast<double>(last_ns - first_ns) * 1e-9;
  const double margin_s = 2.0 * cfg_.knot_dt_s;  // the spline's last interval is poorly constrained
  double duration = cfg_.duration_s;
  if (duration <= 0.0) duration = span_s - start_s - margin_s;
  char window[160];
  std::snprintf(window, sizeof(window), "time window [%.3f, %.3f] s is outside the trajectory [0, %.3f] s", start_s,
                start_s + duration, span_s - margin_s);
  if (start_s < 0.0 || duration < 0.1 || start_s + duration > span_s - margin_s) throw InputError(source, window);

  const int64_t t0_ns = first_ns + static_cast<int64_t>(std::llround(start_s * 200.0)) * kImuStepNs;
  const size_t n_imu = static_cast<size_t>(std::floor(duration * 200.0 + 1e-9)) + 1;
  time_offset_ns_ = static_cast<int64_t>(std::llround(cfg_.time_offset_ms * 1e6));
  for (size_t k = 0; k < n_imu; ++k) {
    imu_stamps_.push_back(t0_ns + static_cast<int64_t>(k) * kImuStepNs);
    if (k % kImuPerFrame == 0) frame_stamps_.push_back(imu_stamps_.back() - time_offset_ns_);
  }
  // Fit only around the window (a long file need not be fitted whole).
  const int64_t keep_lo = t0_ns - kSToNs, keep_hi = imu_stamps_.back() + kSToNs;
  std::vector<GroundTruthSample> window_samples;
  for (const auto& s : samples)
    if (s.t_ns >= keep_lo && s.t_ns <= keep_hi) window_samples.push_back(s);
  traj_ = SplineTrajectory::fit(window_samples, cfg_.knot_dt_s, t0_ns, source);
  if (traj_.startTime() > 1e-9 || traj_.endTime() < toSeconds(imu_stamps_.back()) - 1e-9)
    throw InputError(source, window);

  // IMU computed up front (a few ms) so a const world is safe to share between threads.
  imu_ = synthesizeImu(traj_, calib_.imu.T_B_I, imu_stamps_, 200.0, cfg_.imu, cfg_.seed);

  textures_ = TextureBank::load(cfg_.textures_dir.empty() ? defaultTexturesDir() : cfg_.textures_dir, cfg_.seed,
                                cfg_.texture_smoothing_texels);

  // The scene keeps its clearance from the body and from both cameras. A held clip's room is built around the
  // motion after the join only, as the in-flight clip of the same motion sees it (the same room and objects);
  // the rest and the ramp stay within a few decimetres of the join point.
  std::vector<Eigen::Vector3d> path;
  for (double t = held ? cfg_.hold.joinTime() : 0.0; t <= duration + 1e-9; t += 0.05) {
    const Eigen::Isometry3d T_W_B = traj_.evaluate(t).T_W_B();
    path.push_back(T_W_B.translation());
    path.push_back(T_W_B * calib_.cam0.T_B_C.translation());
    path.push_back(T_W_B * calib_.cam1.T_B_C.translation());
  }
  scene_ = Scene::build(path, cfg_.scene, static_cast<int>(textures_.size()), cfg_.seed);
  light_ = cfg_.light.levels.empty() ? LightProfile(LightPreset::forDifficulty(cfg_.difficulty), duration,
                                                    cfg_.bright_lead_s + (held ? cfg_.hold.joinTime() : 0.0), cfg_.seed)
                                     : LightProfile(cfg_.light);
  rays_[0] = CameraRays::build(calib_.cam0.model, cfg_.sensor.vignetting_power);
  rays_[1] = CameraRays::build(calib_.cam1.model, cfg_.sensor.vignetting_power);

  // Radiance scale: a normally lit frame has mean grey target_mean_dn, judged
  // on a sparse pixel grid of cam0 at a few frames spread over the sequence.
  const Renderer r(scene_, textures_);
  double sum = 0.0;
  size_t count = 0;
  // A held clip meters its motion after the join, as the in-flight clip of the same motion does.
  const size_t first_probe =
      held ? std::min(frame_stamps_.size() - 1,
                      static_cast<size_t>(std::llround(cfg_.hold.joinTime() * 200.0)) / kImuPerFrame)
           : 0;
  const size_t probed = frame_stamps_.size() - first_probe;
  const size_t probes = std::min<size_t>(5, probed);
  for (size_t p = 0; p < probes; ++p) {
    const size_t k = first_probe + (probes > 1 ? p * (probed - 1) / (probes - 1) : 0);
    meterAccumulate(r, k, sum, count);
  }
  const double mean = count > 0 ? sum / static_cast<double>(count) : 0.0;
  radiance_scale_ = static_cast<float>(mean > 1e-9 ? cfg_.sensor.target_mean_dn / mean : 1.0);

  if (cfg_.sensor.isEmva()) {
    for (int c = 0; c < 2; ++c)
      pattern_[c] = FixedPattern::build(cfg_.sensor, rays_[c].width, rays_[c].height,
                                        deriveSeed(cfg_.seed, static_cast<uint64_t>(c) + 1, 0xF1ED));
    const size_t n = frame_stamps_.size();
    if (cfg_.sensor.ae.enabled) {
      std::vector<double> metered(n);
      for (size_t k = 0; k < n; ++k) metered[k] = meteredSignal(k);
      const double frame_dt_s = kImuPerFrame * kImuStepNs * 1e-9;
      exposure_ = runAutoExposure(
          cfg_.sensor.ae, cfg_.sensor.exposure_ms, cfg_.sensor.max_exposure_ms, cfg_.sensor.black_level_dn, frame_dt_s,
          n, [&](size_t k, const FrameExposure& x) { return emvaMeanGrey(cfg_.sensor, metered[k], x); });
    } else {
      exposure_.assign(n, FrameExposure{cfg_.sensor.exposure_ms, cfg_.sensor.gain});
    }
  }
}

void SyntheticWorld::meterAccumulate(const Renderer& r, size_t k, double& sum, size_t& count) const {
  const Eigen::Isometry3d T = T_W_C(0, captureSeconds(frame_stamps_[k]));
  for (int v = 3; v < rays_[0].height; v += 8) {
    for (int u = 3; u < rays_[0].width; u += 8) {
      const size_t i = static_cast<size_t>(v) * rays_[0].width + u;
      sum += rays_[0].vignette[i] *
             r.shade(T.translation(), T.linear() * rays_[0].bearing_C[i].cast<double>(), rays_[0].spread_rad[i]);
      ++count;
    }
  }
}

double SyntheticWorld::meteredSignal(size_t k) const {
  const Renderer r(scene_, textures_);
  double sum = 0.0;
  size_t count = 0;
  meterAccumulate(r, k, sum, count);
  return count > 0 ? radiance_scale_ * illumination(k) * sum / static_cast<double>(count) : 0.0;
}

const std::vector<SynthImuSample>& SyntheticWorld::imuSamples() const {
  return imu_;
}

Eigen::Isometry3d SyntheticWorld::T_W_C(int cam, double t_s) const {
  return traj_.evaluate(t_s).T_W_B() * (cam == 0 ? calib_.cam0.T_B_C : calib_.cam1.T_B_C);
}

double SyntheticWorld::exposureMs(size_t k) const {
  if (cfg_.sensor.isEmva()) return exposure_.at(k).exposure_ms;
  const double e0 = cfg_.sensor.exposure_ms;
  if (!cfg_.blur) return e0;
  // Auto-exposure: lengthen the exposure as the light drops, up to the cap.
  return std::clamp(e0 * light_.base() / std::max(illumination(k), 1e-3), e0, cfg_.sensor.max_exposure_ms);
}

double SyntheticWorld::gain(size_t k) const {
  return cfg_.sensor.isEmva() ? exposure_.at(k).gain : cfg_.sensor.gain;
}

int SyntheticWorld::subframes(size_t k) const {
  if (!cfg_.blur) return 1;
  // emva1288: one render per nominal exposure, rounded (a bright frame exposed
  // a little longer than nominal stays one render, like the legacy 5 ms frames).
  if (cfg_.sensor.isEmva())
    return std::clamp(static_cast<int>(std::lround(exposureMs(k) / cfg_.sensor.exposure_ms)), 1,
                      cfg_.blur_subframes_max);
  return std::clamp(static_cast<int>(std::ceil(exposureMs(k) / cfg_.sensor.exposure_ms - 1e-6)), 1,
                    cfg_.blur_subframes_max);
}

void SyntheticWorld::renderCamera(int cam, size_t k, cv::Mat& signal) const {
  const Renderer r(scene_, textures_);
  const double exp_ms = exposureMs(k);
  const int sub = subframes(k);
  const float scale = static_cast<float>(radiance_scale_ * illumination(k) * exp_ms / cfg_.sensor.exposure_ms);
  const double t_mid = captureSeconds(frame_stamps_.at(k));
  for (int i = 0; i < sub; ++i) {
    // Sub-frames spread over the exposure, centred on the stamp.
    const double t = t_mid + ((i + 0.5) / sub - 0.5) * exp_ms * 1e-3;
    r.render(rays_[cam], T_W_C(cam, t), scale, signal, 0, rays_[cam].height, i > 0, 1.0f / static_cast<float>(sub));
  }
}

StereoImages SyntheticWorld::renderStereo(size_t k) const {
  StereoImages st;
  st.t_ns = frame_stamps_.at(k);
  cv::Mat signal;
  const uint64_t seed0 = deriveSeed(cfg_.seed, 2 * k + 1, 0xCA0), seed1 = deriveSeed(cfg_.seed, 2 * k + 2, 0xCA1);
  if (cfg_.sensor.isEmva()) {
    renderCamera(0, k, signal);
    st.cam0 = applySensorEmva(signal, cfg_.sensor, pattern_[0], exposure_.at(k), seed0);
    renderCamera(1, k, signal);
    st.cam1 = applySensorEmva(signal, cfg_.sensor, pattern_[1], exposure_.at(k), seed1);
    return st;
  }
  renderCamera(0, k, signal);
  st.cam0 = applySensor(signal, cfg_.sensor, seed0);
  renderCamera(1, k, signal);
  st.cam1 = applySensor(signal, cfg_.sensor, seed1);
  return st;
}

cv::Mat SyntheticWorld::renderSignal(int cam, int64_t t_ns, double factor) const {
  const Renderer r(scene_, textures_);
  cv::Mat signal;
  r.render(rays_[cam], T_W_C(cam, captureSeconds(t_ns)), static_cast<float>(radiance_scale_ * factor), signal, 0,
           rays_[cam].height);
  return signal;
}

std::optional<Eigen::Vector3d> SyntheticWorld::landmarkAt(int cam, const Eigen::Vector2d& uv_px, int64_t t_ns) const {
  const CameraModel& model = cam == 0 ? calib_.cam0.model : calib_.cam1.model;
  const Eigen::Isometry3d T = T_W_C(cam, captureSeconds(t_ns));
  SceneHit hit;
  if (!scene_.intersect(T.translation(), T.linear() * model.unproject(uv_px).normalized(), hit)) return std::nullopt;
  return hit.p_W;
}

namespace {

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  if (!out) throw InputError(file.string(), "cannot write");
  out << text;
  if (!out) throw InputError(file.string(), "write failed");
}

std::string matrixYaml(const Eigen::Isometry3d& T) {
  std::string s = "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  char buf[64];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof(buf), "%s%.16g", (r || c) ? ", " : "", T.matrix()(r, c));
      s += buf;
    }
  return s + "]\n";
}

}  // namespace

GenerateSummary generate(const SynthConfig& cfg, const std::string& out_dir, const ProgressFn& progress) {
  const auto t_begin = std::chrono::steady_clock::now();
  std::error_code ec;
  const fs::path root(out_dir);
  if (fs::exists(root, ec)) {
    if (!fs::is_directory(root, ec)) throw InputError(out_dir, "output path exists and is not a folder");
    if (!fs::is_empty(root, ec)) {
      if (!cfg.force) throw InputError(out_dir, "output folder exists and is not empty (use --force to replace it)");
      fs::remove_all(root / "mav0", ec);
      if (ec) throw InputError(out_dir, "cannot remove the old mav0: " + ec.message());
    }
  }
  const SyntheticWorld world(cfg);
  const StereoCalibration& calib = world.calibration();
  const fs::path mav0 = root / "mav0";
  for (const char* d : {"cam0/data", "cam1/data", "imu0", "state_groundtruth_estimate0"}) {
    fs::create_directories(mav0 / d, ec);
    if (ec) throw InputError((mav0 / d).string(), "cannot create folder: " + ec.message());
  }

  // Calibration in EuRoC's own format; the IMU file carries the densities used.
  writeCameraCalibration((mav0 / "cam0/sensor.yaml").string(), calib.cam0, "VI-Sensor cirrus left camera (synthetic)");
  writeCameraCalibration((mav0 / "cam1/sensor.yaml").string(), calib.cam1, "VI-Sensor cirrus right camera (synthetic)");
  ImuCalibration imu_cal = calib.imu;
  imu_cal.rate_hz = 200.0;
  imu_cal.gyro_noise_density = cfg.imu.gyro_noise_density;
  imu_cal.gyro_random_walk = cfg.imu.gyro_random_walk;
  imu_cal.acc_noise_density = cfg.imu.acc_noise_density;
  imu_cal.acc_random_walk = cfg.imu.acc_random_walk;
  writeImuCalibration((mav0 / "imu0/sensor.yaml").string(), imu_cal);
  writeText(mav0 / "body.yaml", "%YAML:1.0\ncomment: lmsckf synthetic sequence (lmsckf_synth), body = IMU frame\n");
  writeText(mav0 / "state_groundtruth_estimate0/sensor.yaml",
            "%YAML:1.0\nsensor_type: visual-inertial\ncomment: Synthetic ground truth, the generating spline sampled "
            "at the IMU stamps, with the true IMU biases.\n" +
                matrixYaml(Eigen::Isometry3d::Identity()));

  // IMU and ground truth (same stamps, 200 Hz).
  const auto& imu = world.imuSamples();
  {
    std::ofstream f(mav0 / "imu0/data.csv");
    std::ofstream g(mav0 / "state_groundtruth_estimate0/data.csv");
    if (!f || !g) throw InputError(mav0.string(), "cannot write imu0 / ground-truth data.csv");
    f << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
         "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
    g << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
         "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], "
         "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
    char buf[512];
    for (const SynthImuSample& s : imu) {
      std::snprintf(buf, sizeof(buf), "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", static_cast<long long>(s.imu.t_ns),
                    s.imu.gyro_radps.x(), s.imu.gyro_radps.y(), s.imu.gyro_radps.z(), s.imu.acc_mps2.x(),
                    s.imu.acc_mps2.y(), s.imu.acc_mps2.z());
      f << buf;
      const TrajectoryState x = world.trajectory().evaluate(world.toSeconds(s.imu.t_ns));
      Eigen::Quaterniond q(x.R_W_B);
      q.normalize();
      if (q.w() < 0.0) q.coeffs() *= -1.0;
      std::snprintf(buf, sizeof(buf),
                    "%lld,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,"
                    "%.12g\n",
                    static_cast<long long>(s.imu.t_ns), x.p_W_B.x(), x.p_W_B.y(), x.p_W_B.z(), q.w(), q.x(), q.y(),
                    q.z(), x.v_W_B.x(), x.v_W_B.y(), x.v_W_B.z(), s.gyro_bias_radps.x(), s.gyro_bias_radps.y(),
                    s.gyro_bias_radps.z(), s.acc_bias_mps2.x(), s.acc_bias_mps2.y(), s.acc_bias_mps2.z());
      g << buf;
    }
    if (!f || !g) throw InputError(mav0.string(), "write failed (imu0 / ground truth)");
  }

  // Frames: rendered in parallel; each frame's noise depends only on (seed, k).
  const auto& stamps = world.frameStamps();
  const size_t n = stamps.size();
  std::vector<double> mean0(n, 0.0), mean1(n, 0.0);
  std::atomic<size_t> next{0};
  std::mutex mu;
  size_t done = 0;
  std::string error;
  // Huffman-only deflate: sensor noise defeats LZ matching anyway, and it is
  // several times faster than the default strategy for the same size.
  const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, cfg.png_compression, cv::IMWRITE_PNG_STRATEGY,
                                cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY};
  auto worker = [&]() {
    try {
      for (size_t k = next++; k < n; k = next++) {
        const StereoImages st = world.renderStereo(k);
        const std::string name = std::to_string(stamps[k]) + ".png";
        if (!cv::imwrite((mav0 / "cam0/data" / name).string(), st.cam0, png) ||
            !cv::imwrite((mav0 / "cam1/data" / name).string(), st.cam1, png))
          throw InputError((mav0 / "cam0/data" / name).string(), "cannot write image");
        mean0[k] = cv::mean(st.cam0)[0];
        mean1[k] = cv::mean(st.cam1)[0];
        std::lock_guard<std::mutex> lock(mu);
        ++done;
        if (progress) progress(done, n);
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mu);
      if (error.empty()) error = e.what();
      next = n;  // stop the others
    }
  };
  const int threads = std::max(1, std::min<int>(cfg.threads, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (!error.empty()) throw InputError(out_dir, error);

  {
    std::ofstream c0(mav0 / "cam0/data.csv"), c1(mav0 / "cam1/data.csv"), lp(mav0 / "light_profile.csv");
    std::ofstream ex(mav0 / "exposure.csv");
    if (!c0 || !c1 || !lp || !ex)
      throw InputError(mav0.string(), "cannot write data.csv / light_profile.csv / exposure.csv");
    ex << "#timestamp [ns],exposure_ms,analog_gain,illumination_factor,subframes\n";
    c0 << "#timestamp [ns],filename\n";
    c1 << "#timestamp [ns],filename\n";
    lp << "#timestamp [ns],illumination_factor,mean_grey_cam0,mean_grey_cam1\n";
    char buf[160];
    for (size_t k = 0; k < n; ++k) {
      const long long t = static_cast<long long>(stamps[k]);
      c0 << t << ',' << t << ".png\n";
      c1 << t << ',' << t << ".png\n";
      std::snprintf(buf, sizeof(buf), "%lld,%.6f,%.3f,%.3f\n", t, world.illumination(k), mean0[k], mean1[k]);
      lp << buf;
      std::snprintf(buf, sizeof(buf), "%lld,%.4f,%.4f,%.6f,%d\n", t, world.exposureMs(k), world.gain(k),
                    world.illumination(k), world.subframes(k));
      ex << buf;
    }
  }

  GenerateSummary s;
  s.mav0_dir = mav0.string();
  s.frames = n;
  s.imu_samples = imu.size();
  s.duration_s = world.toSeconds(world.imuStamps().back());
  s.procedural_textures = world.textures().isProcedural();
  s.textures = world.textures().size();
  s.episodes = world.light().episodes();
  std::vector<Eigen::Vector3d> path;
  for (double t = 0.0; t <= s.duration_s; t += 0.05) path.push_back(world.trajectory().evaluate(t).p_W_B);
  s.min_clearance_m = world.scene().minClearance(path);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return s;
}

}  // namespace lmsckf::synth
