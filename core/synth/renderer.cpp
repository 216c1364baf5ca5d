#include "synth/renderer.h"

#include <algorithm>
#include <cmath>

namespace lmsckf::synth {

CameraRays CameraRays::build(const CameraModel& cam, double vignetting_power) {
  CameraRays r;
  r.width = cam.width();
  r.height = cam.height();
  const size_t n = static_cast<size_t>(r.width) * static_cast<size_t>(r.height);
  r.bearing_C.resize(n);
  r.spread_rad.resize(n);
  r.vignette.resize(n);
  // Unit bearings of the pixel centres plus one extra column and row, so the
  // footprint (angle to the right and lower neighbour) reuses them.
  const int gw = r.width + 1, gh = r.height + 1;
  std::vector<Eigen::Vector3d> grid(static_cast<size_t>(gw) * gh);
  for (int v = 0; v < gh; ++v)
    for (int u = 0; u < gw; ++u)
      grid[static_cast<size_t>(v) * gw + u] = cam.unproject(Eigen::Vector2d(u, v)).normalized();
  for (int v = 0; v < r.height; ++v) {
    for (int u = 0; u < r.width; ++u) {
      const Eigen::Vector3d& b = grid[static_cast<size_t>(v) * gw + u];
      const Eigen::Vector3d& bu = grid[static_cast<size_t>(v) * gw + u + 1];
      const Eigen::Vector3d& bv = grid[static_cast<size_t>(v + 1) * gw + u];
      const double spread =
          std::max(std::acos(std::clamp(b.dot(bu), -1.0, 1.0)), std::acos(std::clamp(b.dot(bv), -1.0, 1.0)));
      const size_t i = static_cast<size_t>(v) * r.width + u;
      r.bearing_C[i] = b.cast<float>();
      r.spread_rad[i] = static_cast<float>(spread);
      r.vignette[i] = static_cast<float>(std::pow(std::max(b.z(), 0.0), vignetting_power));
      if (b.z() > 1e-6) {
        r.x_lo = std::min(r.x_lo, b.x() / b.z()), r.x_hi = std::max(r.x_hi, b.x() / b.z());
        r.y_lo = std::min(r.y_lo, b.y() / b.z()), r.y_hi = std::max(r.y_hi, b.y() / b.z());
      }
    }
  }
  return r;
}

float Renderer::shade(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W, double spread_rad,
                      const std::vector<int>* candidates) const {
  SceneHit hit;
  if (!scene_->intersect(o_W, d_W, hit, candidates)) return 0.0f;
  const double cosang = std::abs(hit.n_W.dot(d_W));
  const double irr = scene_->irradiance(hit.p_W, hit.n_W);
  if (!hit.material) return static_cast<float>(hit.marker_reflectance * irr);
  const SurfaceMaterial& m = *hit.material;
  const MipTexture& tex = (*textures_)[static_cast<size_t>(m.texture) % textures_->size()];
  // Footprint on the surface: distance x angular size, stretched at grazing
  // incidence (sqrt: a compromise between the two axes of the anisotropic
  // footprint, so floors neither alias nor blur away).
  const double foot_m = hit.t * spread_rad / std::sqrt(std::max(cosang, 0.02));
  const double foot_texels = foot_m / m.scale_m * MipTexture::kSize;
  const float refl =
      m.bias + m.gain * tex.sample(hit.s_m / m.scale_m + m.offset_u, hit.t_m / m.scale_m + m.offset_v, foot_texels);
  return static_cast<float>(refl * irr);
}

void Renderer::render(const CameraRays& rays, const Eigen::Isometry3d& T_W_C, float scale, cv::Mat& out, int row_begin,
                      int row_end, bool accumulate, float weight) const {
  if (out.rows != rays.height || out.cols != rays.width || out.type() != CV_32F) {
    out.create(rays.height, rays.width, CV_32F);
    accumulate = false;
  }
  const Eigen::Matrix3d R = T_W_C.linear();
  const Eigen::Vector3d o = T_W_C.translation();
  // Frustum culling: only objects the camera can see are searched per ray.
  const std::vector<int> visible = scene_->objectsInFrustum(R, o, rays.x_lo, rays.x_hi, rays.y_lo, rays.y_hi);
  for (int v = row_begin; v < row_end; ++v) {
    float* row = out.ptr<float>(v);
    for (int u = 0; u < rays.width; ++u) {
      const size_t i = static_cast<size_t>(v) * rays.width + u;
      const Eigen::Vector3d d = R * rays.bearing_C[i].cast<double>();
      const float val = scale * rays.vignette[i] * shade(o, d, rays.spread_rad[i], &visible);
      row[u] = accumulate ? row[u] + weight * val : weight * val;
    }
  }
}

}  // namespace lmsckf::synth
