#include "pipeline/pipeline.h"

namespace lmsckf::pipeline {

Pipeline::Pipeline(const StereoCalibration& calibration, const PipelineConfig& config)
    : config_(config), tracker_(calibration, config.tracker), backend_(calibration, config.msckf) {
  if (config_.enhance) enhancer_ = std::make_unique<enhance::StereoEnhancer>(config_.enhancer);
  if (config_.bias_correction) bias_ = std::make_unique<bias::GyroBiasCorrector>(config_.gyro_bias, calibration.imu);
}

void Pipeline::addImu(const ImuSample& sample) {
  if (bias_) {
    StageTimer::Span s(t_bias_);
    bias_->addImu(sample);
  }
  {
    StageTimer::Span s(t_track_);
    tracker_.addImu(sample);
  }
  StageTimer::Span s(t_backend_);
  backend_.addImu(sample);
}

FrameResult Pipeline::addStereo(const StereoImages& images) {
  FrameResult r;
  r.t_ns = images.t_ns;
  StereoImages enhanced;
  if (enhancer_) {
    StageTimer::Span s(t_enhance_);
    enhanced = enhancer_->process(images);
    r.enhanced = enhancer_->lastStats().applied != enhance::Mode::kBypass;
  }
  const StereoImages& to_track = enhancer_ ? enhanced : images;
  FeatureFrame features;
  {
    StageTimer::Span s(t_track_);
    if (bias_) tracker_.setGyroBias(bias_->estimate());
    features = tracker_.track(to_track);
  }
  r.features = features.features.size();
  for (const FeatureObservation& f : features.features) r.stereo_features += f.has_cam1 ? 1 : 0;
  {
    StageTimer::Span s(t_backend_);
    if (bias_) backend_.addGyroBias(bias_->estimate());
    r.odometry = backend_.addFeatures(features);
  }
  t_enhance_.endFrame();
  t_bias_.endFrame();
  t_track_.endFrame();
  t_backend_.endFrame();
  return r;
}

std::vector<TimingSummary> Pipeline::timing() const {
  std::vector<TimingSummary> out{t_enhance_.summary(), t_bias_.summary(), t_track_.summary(), t_backend_.summary()};
  const size_t n = t_track_.cpuPerFrameMs().size();
  std::vector<double> cpu(n, 0.0), wall(n, 0.0);
  for (const StageTimer* t : {&t_enhance_, &t_bias_, &t_track_, &t_backend_}) {
    for (size_t k = 0; k < n; ++k) {
      cpu[k] += t->cpuPerFrameMs()[k];
      wall[k] += t->wallPerFrameMs()[k];
    }
  }
  out.push_back(summarize("pipeline", cpu, wall));
  return out;
}

}  // namespace lmsckf::pipeline
