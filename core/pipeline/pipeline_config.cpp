#include "pipeline/pipeline_config.h"

namespace lmsckf::pipeline {

void PipelineConfig::readSwitches(const ConfigNode& root, PipelineConfig& c) {
  const ConfigNode p = root.child("pipeline");
  p.read("enhance", c.enhance);
  p.read("bias_correction", c.bias_correction);
  p.finish();
}

PipelineConfig PipelineConfig::fromYaml(const ConfigNode& root) {
  PipelineConfig c;
  readSwitches(root, c);
  c.enhancer = enhance::EnhanceConfig::fromYaml(root.child("enhance"));
  c.tracker = track::TrackerConfig::fromYaml(root.child("tracker"));
  c.gyro_bias = bias::GyroBiasConfig::fromYaml(root.child("gyro_bias"));
  c.msckf = msckf::MsckfConfig::fromYaml(root.child("msckf"));
  root.finish();
  return c;
}

}  // namespace lmsckf::pipeline
