# The combined L-MSCKF parameter file, read by lmsckf_run (lmsckf::pipeline::PipelineConfig)
# and section by section by the components. Every section is parsed by its module's fromYaml:
#   enhance   -> lmsckf::enhance::EnhanceConfig   (docs/enhance.md)
#   tracker   -> lmsckf::track::TrackerConfig     (launch_cfg/params/tracker.yaml lists every key)
#   gyro_bias -> lmsckf::bias::GyroBiasConfig     (docs/bias.md)
#   msckf     -> lmsckf::msckf::MsckfConfig       (core/msckf/msckf_config.h)
# Absent keys keep the module's defaults (which work on EuRoC); unknown keys are errors.

pipeline:
  enhance: true           # --no-enhance overrides
  bias_correction: true   # --no-bias-correction overrides

enhance:
  mode: noise_aware       # enhance only dark pairs with signal, denoised before the high-emphasis branch (docs/enhance.md); auto = the paper's combined filter while dark

tracker: {}

gyro_bias:
  mode: error_state

msckf:
  gyro_bias_fusion: initial   # off | initial | continuous
  triangulation:              # sub-map; every key and its range: launch_cfg/params/msckf.yaml
    max_reproj_px: 3.0
    max_depth_m: 60.0
  dynamic_init:               # start in motion (a backend restarted in flight, a clip cut mid-motion); static
    enabled: true             # initialization stays preferred when still. docs/msckf.md, "Dynamic initialization"
