#pragma once
// The combined parameter file of the whole L-MSCKF (launch_cfg/params/pipeline.yaml):
//
//   pipeline:   { enhance: true, bias_correction: true }   # this module
//   enhance:    { ... }   # enhance::EnhanceConfig::fromYaml
//   tracker:    { ... }   # track::TrackerConfig::fromYaml
//   gyro_bias:  { ... }   # bias::GyroBiasConfig::fromYaml
//   msckf:      { ... }   # msckf::MsckfConfig::fromYaml
//
// Each section is parsed by its module (so the DDS components read the same
// file); an absent section means that module's defaults; an unknown
// top-level key is an error.
#include <string>

#include "bias/gyro_bias_config.h"
#include "common/config.h"
#include "enhance/enhance_config.h"
#include "msckf/msckf_config.h"
#include "track/tracker_config.h"

namespace lmsckf::pipeline {

/// Switches of the optional stages plus every module's config (the file comment gives the YAML layout).
struct PipelineConfig {
  /// Run the low-light enhancer before the tracker (false: raw images; `--no-enhance`).
  bool enhance = true;
  /// Run the gyro-bias corrector: its estimate goes to the tracker's gyro
  /// prior and to the backend (fused as msckf.gyro_bias_fusion says);
  /// false: neither gets one (`--no-bias-correction`).
  bool bias_correction = true;

  enhance::EnhanceConfig enhancer;
  track::TrackerConfig tracker;
  bias::GyroBiasConfig gyro_bias;
  msckf::MsckfConfig msckf;

  /// Every section; throws ConfigError naming the key for a bad value or an unknown key at any level.
  static PipelineConfig fromYaml(const ConfigNode& root);
  /// Only the `pipeline:` section (enhance, bias_correction) into `c`: the
  /// DDS components read it to know which optional stages run, then parse
  /// their own module's section themselves.
  static void readSwitches(const ConfigNode& root, PipelineConfig& c);
  /// fromYaml of a file; ConfigError also when it cannot be read or parsed.
  static PipelineConfig fromYamlFile(const std::string& file) { return fromYaml(ConfigNode::loadFile(file)); }
};

}  // namespace lmsckf::pipeline
