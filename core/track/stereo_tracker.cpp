#include "track/stereo_tracker.h"

#include <chrono>

#include "common/error.h"
#include "common/image_noise.h"

namespace lmsckf::track {

namespace {

double msSince(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

/// The config, validated before any phase copies it.
const TrackerConfig& validated(const TrackerConfig& config) {
  config.validate();
  return config;
}

}  // namespace

StereoTracker::StereoTracker(const StereoCalibration& calibration, const TrackerConfig& config)
    : calib_(calibration),
      config_(validated(config)),
      gyro_(config.imu_buffer_size, config.imu_max_gap_s),
      klt_(config_),
      temporal_(calib_, config_),
      birth_(calib_, config_),
      stereo_(calib_, config_),
      rng_(config_.ransac.seed) {
  for (const CameraCalibration* c : {&calib_.cam0, &calib_.cam1}) {
    if (c->model.width() <= 0 || c->model.height() <= 0 || !(c->model.fu() > 0.0) || !(c->model.fv() > 0.0))
      throw InputError("calibration", c->name + ": image size and focal lengths must be positive");
  }
  if (config_.landmark_check.enabled) landmarks_.emplace(calib_, config_);
}

void StereoTracker::addImu(const ImuSample& sample) {
  gyro_.add(sample);
}

void StereoTracker::setGyroBias(const GyroBiasEstimate& bias) {
  if (!bias.valid) return;
  if (!bias.bias_radps.allFinite()) throw InputError("gyro_bias", "bias estimate is not finite");
  gyro_.setBias(bias.bias_radps);
}

void StereoTracker::reset() {
  prev_.valid = false;
  prev_.tracks.clear();
  prev_.pyr0.clear();
  birth_.reset();
  if (landmarks_) landmarks_->reset();
}

void StereoTracker::checkImage(const cv::Mat& img, const CameraModel& model, const char* which, int64_t t_ns) const {
  const std::string src = std::string("stereo images t_ns=") + std::to_string(t_ns);
  if (img.empty()) throw InputError(src, std::string(which) + " image is empty");
  if (img.type() != CV_8UC1) throw InputError(src, std::string(which) + " image must be mono8 (CV_8UC1)");
  if (img.cols != model.width() || img.rows != model.height())
    throw InputError(src, std::string(which) + " image is " + std::to_string(img.cols) + "x" +
                              std::to_string(img.rows) + ", calibration says " + std::to_string(model.width()) + "x" +
                              std::to_string(model.height()));
}

double StereoTracker::meanGrey(const cv::Mat& img) {
  // Every 8th pixel of every 8th row: the gain, not the exact mean, is wanted.
  uint64_t sum = 0, n = 0;
  for (int v = 4; v < img.rows; v += 8) {
    const uint8_t* row = img.ptr<uint8_t>(v);
    for (int u = 4; u < img.cols; u += 8) sum += row[u], ++n;
  }
  return n > 0 ? double(sum) / double(n) : 0.0;
}

FeatureFrame StereoTracker::track(const StereoImages& images) {
  const auto t_start = std::chrono::steady_clock::now();
  checkImage(images.cam0, calib_.cam0.model, "cam0", images.t_ns);
  const bool has_cam1 = images.hasCam1();
  if (has_cam1) checkImage(images.cam1, calib_.cam1.model, "cam1", images.t_ns);
  if (prev_.valid && images.t_ns <= prev_.t_ns)
    throw InputError("stereo images t_ns=" + std::to_string(images.t_ns),
                     "stamp is not after the previous frame's (" + std::to_string(prev_.t_ns) + ")");

  FrameContext ctx(images, frame_index_, pyr0_, pyr1_);
  TrackerStats& stats = ctx.stats;
  stats.t_ns = images.t_ns;
  stats.frame_index = frame_index_;
  stats.has_cam1 = has_cam1;

  // 0. Image statistics and pyramids.
  if (config_.klt_gain_compensation) ctx.mean_grey0 = meanGrey(images.cam0);
  if (config_.zncc_noise_aware || config_.fast_noise_factor > 0.0 || config_.fast_retry_noise_factor > 0.0) {
    stats.noise_sigma_cam0 = noiseSigmaGrey(images.cam0);
    ctx.noise_sigma0 = stats.noise_sigma_cam0;
  }
  if (config_.zncc_noise_aware) {
    if (prev_.valid) ctx.patch_noise_var = prev_.patch_noise_var;
    ctx.noise_var0 = stats.noise_sigma_cam0 * stats.noise_sigma_cam0;
    if (has_cam1) {
      stats.noise_sigma_cam1 = noiseSigmaGrey(images.cam1);
      ctx.noise_var1 = stats.noise_sigma_cam1 * stats.noise_sigma_cam1;
    }
  }
  klt_.buildPyramid(images.cam0, pyr0_, true);  // source of temporal (next frame), stereo and backward KLT
  // cam1 is a KLT target, and a source only for the new features' left-right check.
  if (has_cam1) klt_.buildPyramid(images.cam1, pyr1_, config_.stereo_new_lr_check_px > 0.0);
  auto t_phase = std::chrono::steady_clock::now();
  stats.time_pyramid_ms = std::chrono::duration<double, std::milli>(t_phase - t_start).count();

  // 1. Temporal tracking.
  if (prev_.valid) {
    ctx.prior = temporal_.rotationPrior(gyro_, prev_.t_ns, ctx.t_ns, stats);
    temporal_.run(prev_, ctx, rng_);
  }
  // 2. Birth.
  birth_.prune(ctx);
  stats.time_temporal_ms = msSince(t_phase);
  birth_.detect(ctx);
  stats.time_detect_ms = msSince(t_phase);
  // 3. Stereo matching; the candidates that survive it become tracks.
  stereo_.run(ctx, rng_);
  birth_.alignTemplates(ctx);
  birth_.block(ctx);
  stats.time_stereo_ms = msSince(t_phase);
  for (Track& t : ctx.tracks)
    if (t.id == 0) {
      t.id = next_id_++;
      ++stats.new_features;
    }
  // 4. Landmark check.
  if (landmarks_) landmarks_->run(ctx);
  stats.time_landmark_ms = msSince(t_phase);

  FeatureFrame out;
  out.t_ns = images.t_ns;
  out.features.reserve(ctx.tracks.size());
  for (const Track& t : ctx.tracks) {
    FeatureObservation o;
    o.id = t.id;
    o.age = t.age;
    o.uv0_px = toEigen(t.uv0);
    o.xy0_norm = t.xy0;
    o.has_cam1 = t.has_cam1;
    if (t.has_cam1) {
      o.uv1_px = toEigen(t.uv1);
      o.xy1_norm = t.xy1;
    }
    out.features.push_back(o);
    stats.features_out_stereo += t.has_cam1;
  }
  stats.features_out = int(out.features.size());

  prev_.tracks.swap(ctx.tracks);
  std::swap(prev_.pyr0, pyr0_);
  prev_.mean_grey0 = ctx.mean_grey0;
  prev_.noise_var0 = ctx.noise_var0;
  prev_.patch_noise_var = ctx.patch_noise_var;
  prev_.t_ns = images.t_ns;
  prev_.valid = true;
  ++frame_index_;
  gyro_.discardBefore(images.t_ns);
  stats.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  stats_ = stats;
  return out;
}

}  // namespace lmsckf::track
