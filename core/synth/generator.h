#pragma once
// The synthetic world (trajectory, IMU, scene, light, cameras) and the writer
// of a EuRoC ASL folder:
//   mav0/cam0|cam1/{data.csv, data/<ns>.png, sensor.yaml}   752x480 mono8, 20 Hz
//   mav0/imu0/{data.csv, sensor.yaml}                        200 Hz
//   mav0/state_groundtruth_estimate0/data.csv                200 Hz, 17 columns, true biases
//   mav0/body.yaml, mav0/light_profile.csv                   per frame: stamp, factor, mean grey
//   mav0/exposure.csv                                        per frame: stamp, exposure, gain, factor, sub-frames
// Camera frames are exposed at every 10th IMU stamp, like EuRoC; the middle of
// the exposure is the capture time. Their stamps are the capture time minus the
// camera-IMU time offset t_d (time_offset_ms, 0 by default: stamps = IMU stamps),
// so that stamp + t_d = IMU time.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/types.h"
#include "dataset/calibration.h"
#include "synth/imu_synth.h"
#include "synth/light_profile.h"
#include "synth/renderer.h"
#include "synth/scene.h"
#include "synth/spline_trajectory.h"
#include "synth/synth_config.h"
#include "synth/texture.h"

namespace lmsckf::synth {

/// Owns the whole world; immutable after construction except through mutableScene(). Copies its config.
class SyntheticWorld {
 public:
  /// Loads calibration, trajectory and textures, builds scene and light.
  /// Throws InputError (unreadable trajectory, window outside it, bad calibration).
  explicit SyntheticWorld(const SynthConfig& cfg);

  const SynthConfig& config() const { return cfg_; }
  const StereoCalibration& calibration() const { return calib_; }
  const SplineTrajectory& trajectory() const { return traj_; }
  const Scene& scene() const { return scene_; }
  Scene& mutableScene() { return scene_; }  ///< e.g. addMarker() in tests
  const LightProfile& light() const { return light_; }
  const TextureBank& textures() const { return textures_; }

  /// Output stamps (ns), increasing. Frame stamps are the written camera stamps: every 10th IMU stamp minus
  /// the time offset t_d.
  const std::vector<int64_t>& imuStamps() const { return imu_stamps_; }
  const std::vector<int64_t>& frameStamps() const { return frame_stamps_; }
  /// Trajectory time (s) of an IMU-clock stamp (ns).
  double toSeconds(int64_t t_ns) const { return static_cast<double>(t_ns - traj_.t0Ns()) * 1e-9; }
  /// Trajectory time (s) at which the frame with camera stamp `stamp_ns` was exposed: stamp + t_d.
  double captureSeconds(int64_t stamp_ns) const { return toSeconds(stamp_ns + time_offset_ns_); }
  /// The time offset t_d (ns) of the written camera stamps (config time_offset_ms, rounded to 1 ns).
  int64_t timeOffsetNs() const { return time_offset_ns_; }
  /// Noisy IMU samples with the true biases (deterministic per seed). All const
  /// methods are safe to call from several threads at once.
  const std::vector<SynthImuSample>& imuSamples() const;

  /// Pose of camera `cam` (0/1) in the world at trajectory time t_s: T_W_C = T_W_B * T_B_C.
  Eigen::Isometry3d T_W_C(int cam, double t_s) const;
  /// Illumination factor, exposure (ms), analog gain and number of rendered
  /// sub-frames (motion blur) of frame k.
  double illumination(size_t k) const { return light_.factor(captureSeconds(frame_stamps_.at(k))); }
  double exposureMs(size_t k) const;
  double gain(size_t k) const;
  int subframes(size_t k) const;
  /// Mean noise-free signal of cam0 at frame k (DN at unit gain, nominal
  /// exposure, this frame's light) on a sparse pixel grid: what auto-exposure meters.
  double meteredSignal(size_t k) const;
  /// Fixed-pattern noise of camera `cam` (emva1288; zero pattern otherwise).
  const FixedPattern& fixedPattern(int cam) const { return pattern_[cam]; }
  /// Frame k of the sequence, sensor noise applied (deterministic per seed and k).
  StereoImages renderStereo(size_t k) const;
  /// Noise-free radiance image (DN units at unit gain) of camera `cam` at camera stamp t_ns
  /// and illumination factor `factor`, without blur.
  cv::Mat renderSignal(int cam, int64_t t_ns, double factor) const;
  /// World point seen by pixel uv of camera `cam` at camera stamp t_ns (nullopt: no hit).
  std::optional<Eigen::Vector3d> landmarkAt(int cam, const Eigen::Vector2d& uv_px, int64_t t_ns) const;
  /// Multiplier from scene radiance to DN (chosen so normal light gives target_mean_dn).
  float radianceScale() const { return radiance_scale_; }

 private:
  void renderCamera(int cam, size_t k, cv::Mat& signal) const;
  /// Adds the vignetted radiance of cam0's sparse grid at frame k to sum/count.
  void meterAccumulate(const Renderer& r, size_t k, double& sum, size_t& count) const;
  SynthConfig cfg_;
  StereoCalibration calib_;
  SplineTrajectory traj_;
  TextureBank textures_;
  Scene scene_;
  LightProfile light_;
  CameraRays rays_[2];
  std::vector<int64_t> imu_stamps_, frame_stamps_;
  int64_t time_offset_ns_ = 0;
  std::vector<SynthImuSample> imu_;
  float radiance_scale_ = 1.0f;
  FixedPattern pattern_[2];
  std::vector<FrameExposure> exposure_;  // emva1288: per frame, from auto-exposure
};

/// What generate() wrote.
struct GenerateSummary {
  std::string mav0_dir;  ///< the written mav0 folder
  size_t frames = 0, imu_samples = 0;
  double duration_s = 0.0;            ///< sequence length, s
  double wall_s = 0.0;                ///< time generate() took, s
  double min_clearance_m = 0.0;       ///< closest approach of the body path to a scene object, m
  bool procedural_textures = false;   ///< textures generated, not loaded from files
  size_t textures = 0;                ///< textures loaded or generated
  std::vector<DarkEpisode> episodes;  ///< the light profile's dark episodes
};

/// Progress: (frames done, frames total).
using ProgressFn = std::function<void(size_t, size_t)>;

/// Writes the whole sequence to `out_dir`/mav0. Throws InputError when
/// out_dir exists and is not empty (unless cfg.force), and for bad input.
GenerateSummary generate(const SynthConfig& cfg, const std::string& out_dir, const ProgressFn& progress = {});

}  // namespace lmsckf::synth
