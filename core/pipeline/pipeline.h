#pragma once
// The whole L-MSCKF in one process, without transport: the reference the DDS
// graph must reproduce, and the engine of lmsckf_run.
//
//   IMU ──► GyroBiasCorrector ──► bias estimate ──┬──► StereoTracker (gyro prior)
//    │                                             └──► Estimator.addGyroBias
//    ├──► StereoTracker.addImu (raw gyro; the tracker subtracts the bias it was given)
//    └──► Estimator.addImu (raw; the filter estimates its own b_g and fuses the corrector's)
//   stereo ──► StereoEnhancer ──► StereoTracker.track ──► Estimator.addFeatures ──► odometry
//
// Feed events in timestamp order (IMU samples with a frame's stamp first, as
// EurocPlayer does). Pure and deterministic: no threads, no I/O, no clocks
// except for the timing it reports. With `enhance` off the images go to the
// tracker untouched; with `bias_correction` off no bias estimate is made and
// neither tracker nor backend gets one (plain S-MSCKF behaviour).
#include <memory>
#include <optional>

#include "bias/gyro_bias_corrector.h"
#include "common/feature_frame.h"
#include "common/odometry.h"
#include "common/types.h"
#include "dataset/calibration.h"
#include "enhance/stereo_enhancer.h"
#include "msckf/estimator.h"
#include "pipeline/pipeline_config.h"
#include "pipeline/stage_timer.h"
#include "track/stereo_tracker.h"

namespace lmsckf::pipeline {

/// What addStereo() produced for one frame.
struct FrameResult {
  int64_t t_ns = 0;                          ///< the images' stamp, ns
  std::optional<OdometryEstimate> odometry;  ///< nullopt while the backend is not initialized
  size_t features = 0;                       ///< tracked features given to the backend
  size_t stereo_features = 0;                ///< of which with a cam1 match
  bool enhanced = false;                     ///< the enhancer changed the images
};

/// Owns every stage; copies the config (the stages copy the calibration they need). Not thread-safe.
class Pipeline {
 public:
  /// Throws ConfigError / InputError from the stages' constructors.
  Pipeline(const StereoCalibration& calibration, const PipelineConfig& config);

  /// Feeds one IMU sample to the corrector (when on), the tracker and the backend.
  void addImu(const ImuSample& sample);
  /// Enhances (when on), tracks and updates the backend with one stereo pair; closes the frame's timing. May
  /// throw InputError for images a stage rejects (lmsckf_run screens them with InputGuard first).
  FrameResult addStereo(const StereoImages& images);

  const PipelineConfig& config() const { return config_; }
  msckf::EstimatorStatus backendStatus() const { return backend_.status(); }
  const msckf::Estimator& backend() const { return backend_; }
  /// nullptr when bias correction is off.
  const bias::GyroBiasCorrector* biasCorrector() const { return bias_ ? bias_.get() : nullptr; }
  const track::StereoTracker& tracker() const { return tracker_; }

  /// Per-frame timing of the four stages (enhance, bias, track, backend) and their sum ("pipeline").
  std::vector<TimingSummary> timing() const;
  /// Per-stage timers (IMU-rate work charged to the next frame).
  const StageTimer& enhanceTimer() const { return t_enhance_; }
  const StageTimer& biasTimer() const { return t_bias_; }
  const StageTimer& trackTimer() const { return t_track_; }
  const StageTimer& backendTimer() const { return t_backend_; }

 private:
  PipelineConfig config_;
  std::unique_ptr<enhance::StereoEnhancer> enhancer_;  ///< null when off
  std::unique_ptr<bias::GyroBiasCorrector> bias_;      ///< null when off
  track::StereoTracker tracker_;
  msckf::Estimator backend_;
  StageTimer t_enhance_{"enhance"}, t_bias_{"gyro_bias"}, t_track_{"track"}, t_backend_{"backend"};
};

}  // namespace lmsckf::pipeline
