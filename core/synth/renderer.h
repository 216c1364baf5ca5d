#pragma once
// Ray-casting renderer.
//
// Rays: one per pixel centre through the real radial-tangential (or
// equidistant) model, precomputed once per camera (CameraModel::unproject),
// with the angular pixel footprint (for mip-map level selection) and the
// natural vignetting cos^k of the ray angle. The sensor models are in
// sensor_model.h.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "dataset/camera_model.h"
#include "synth/scene.h"
#include "synth/sensor_model.h"
#include "synth/texture.h"

namespace lmsckf::synth {

/// Per-pixel rays of one camera, in the camera frame C.
struct CameraRays {
  int width = 0, height = 0;                      ///< px
  std::vector<Eigen::Vector3f> bearing_C;         ///< unit ray of each pixel centre, row-major
  std::vector<float> spread_rad;                  ///< angular size of the pixel, rad
  std::vector<float> vignette;                    ///< cos(theta)^power
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  ///< span of x/z and y/z over all rays (frustum)
  /// The rays of `cam`'s pixel centres; vignette = cos(angle to the optical axis)^vignetting_power.
  static CameraRays build(const CameraModel& cam, double vignetting_power);
};

/// Keeps pointers to the scene and the textures, which must outlive it. The const calls only read, so several
/// threads may render disjoint rows at once.
class Renderer {
 public:
  Renderer(const Scene& scene, const TextureBank& textures) : scene_(&scene), textures_(&textures) {}
  /// Scene radiance (reflectance x irradiance x vignetting) of rows [row_begin,
  /// row_end) into `out` (CV_32F, rays size), multiplied by `scale` and added
  /// (weighted by `weight`) to what is there when `accumulate`.
  void render(const CameraRays& rays, const Eigen::Isometry3d& T_W_C, float scale, cv::Mat& out, int row_begin,
              int row_end, bool accumulate = false, float weight = 1.0f) const;
  /// Radiance of one ray from o_W along the unit direction d_W (no vignetting), 0 for a miss; `spread_rad` is the
  /// ray's footprint (texture filtering), `candidates` as Scene::intersect.
  float shade(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W, double spread_rad,
              const std::vector<int>* candidates = nullptr) const;

 private:
  const Scene* scene_;
  const TextureBank* textures_;
};

}  // namespace lmsckf::synth
