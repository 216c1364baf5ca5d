#pragma once
// Ray-casting renderer and camera sensor model.
//
// Rays: one per pixel centre through the real radial-tangential (or
// equidistant) model, precomputed once per camera (CameraModel::unproject),
// with the angular pixel footprint (for mip-map level selection) and the
// natural vignetting cos^k of the ray angle.
//
// Sensor (per pixel, in this order): electrons = signal_dn * e_per_dn;
// photon shot noise (Gaussian approximation of Poisson, sigma = sqrt(e));
// read noise; analog gain; black level; rounding to 8 bit with clipping.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "dataset/camera_model.h"
#include "synth/scene.h"
#include "synth/texture.h"

namespace lmsckf::synth {

struct CameraRays {
  int width = 0, height = 0;
  std::vector<Eigen::Vector3f> bearing_C;         ///< unit ray of each pixel centre, row-major
  std::vector<float> spread_rad;                  ///< angular size of the pixel
  std::vector<float> vignette;                    ///< cos(theta)^power
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  ///< span of x/z and y/z over all rays (frustum)
  static CameraRays build(const CameraModel& cam, double vignetting_power);
};

struct SensorConfig {
  double target_mean_dn = 110.0;  ///< mean grey of a normally lit frame (sets the radiance scale)
  double full_well_e = 6000.0;    ///< electrons at DN 255 at unit gain
  double read_noise_e = 5.0;      ///< electrons RMS
  double gain = 1.0;              ///< analog gain
  double black_level_dn = 1.0;
  double exposure_ms = 5.0;       ///< nominal exposure in normal light
  double max_exposure_ms = 20.0;  ///< longest exposure (auto-exposure in the dark, with blur)
  double vignetting_power = 2.0;
  bool noise = true;
};

class Renderer {
 public:
  Renderer(const Scene& scene, const TextureBank& textures) : scene_(&scene), textures_(&textures) {}
  /// Scene radiance (reflectance x irradiance x vignetting) of rows [row_begin,
  /// row_end) into `out` (CV_32F, rays size), multiplied by `scale` and added
  /// (weighted by `weight`) to what is there when `accumulate`.
  void render(const CameraRays& rays, const Eigen::Isometry3d& T_W_C, float scale, cv::Mat& out, int row_begin,
              int row_end, bool accumulate = false, float weight = 1.0f) const;
  /// Radiance of one ray (no vignetting), 0 for a miss.
  float shade(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W, double spread_rad,
              const std::vector<int>* candidates = nullptr) const;

 private:
  const Scene* scene_;
  const TextureBank* textures_;
};

/// Converts signal (mean DN at unit gain, CV_32F) to an 8-bit image with the
/// sensor's noise; deterministic for a given `seed`.
cv::Mat applySensor(const cv::Mat& signal_dn, const SensorConfig& cfg, uint64_t seed);

}  // namespace lmsckf::synth
