// Rendering geometry: rays go through the real calibration, so a 3D point
// projected with CameraModel lands where the renderer draws it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "synth/generator.h"

namespace lmsckf::synth {
namespace {

SynthConfig shortConfig() {
  SynthConfig c;
  c.builtin = "figure8";
  c.duration_s = 1.0;
  c.difficulty = "none";
  c.seed = 5;
  return c;
}

TEST(SynthRender, PixelLandmarkReprojectsOntoThePixelInBothCameras) {
  const SyntheticWorld world(shortConfig());
  const StereoCalibration& cal = world.calibration();
  const int64_t t_ns = world.frameStamps()[10];
  const double t_s = world.toSeconds(t_ns);
  int checked = 0, cross = 0, cross_ok = 0;
  for (int v = 5; v < 480; v += 47) {
    for (int u = 5; u < 752; u += 61) {
      const Eigen::Vector2d uv(u + 0.25, v + 0.5);
      const auto p_W = world.landmarkAt(0, uv, t_ns);
      ASSERT_TRUE(p_W.has_value());  // closed room: every ray hits something
      const Eigen::Vector3d p_C0 = world.T_W_C(0, t_s).inverse() * *p_W;
      const auto uv0 = cal.cam0.model.project(p_C0);
      ASSERT_TRUE(uv0.has_value());
      EXPECT_LT((*uv0 - uv).norm(), 1e-3) << "cam0 pixel " << uv.transpose();
      ++checked;
      // Into the right camera: the same point unless occluded there.
      const auto uv1 = cal.cam1.model.project(world.T_W_C(1, t_s).inverse() * *p_W);
      if (!uv1 || !cal.cam1.model.isInImage(*uv1, 2.0)) continue;
      ++cross;
      const auto q_W = world.landmarkAt(1, *uv1, t_ns);
      if (q_W && (*q_W - *p_W).norm() < 1e-4) ++cross_ok;
    }
  }
  EXPECT_GT(checked, 50);
  EXPECT_GT(cross, 30);
  EXPECT_GE(cross_ok, cross * 9 / 10);  // a few may be occluded by box edges in cam1
}

// The truth checker of lmsckf_track ray-casts with landmarkAt (double
// unproject, every object); the renderer casts the precomputed float
// bearings against the frustum-culled objects. They must see the same
// surface, or "outliers" would be renderer/truth disagreements.
TEST(SynthRender, RendererRaysAndLandmarkAtHitTheSameSurface) {
  const SyntheticWorld world(shortConfig());
  const StereoCalibration& cal = world.calibration();
  const Scene& scene = world.scene();
  long checked = 0, other_surface = 0;
  double max_dt = 0.0;
  for (int cam = 0; cam < 2; ++cam) {
    const CameraModel& m = cam == 0 ? cal.cam0.model : cal.cam1.model;
    const CameraRays rays = CameraRays::build(m, 2.0);
    for (const size_t k : {size_t(3), size_t(12)}) {
      const Eigen::Isometry3d T = world.T_W_C(cam, world.toSeconds(world.frameStamps()[k]));
      const std::vector<int> visible =
          scene.objectsInFrustum(T.linear(), T.translation(), rays.x_lo, rays.x_hi, rays.y_lo, rays.y_hi);
      for (int v = 0; v < rays.height; v += 3) {
        for (int u = 0; u < rays.width; u += 3) {
          const size_t i = size_t(v) * size_t(rays.width) + size_t(u);
          SceneHit r, t;
          ASSERT_TRUE(scene.intersect(T.translation(), T.linear() * rays.bearing_C[i].cast<double>(), r, &visible));
          ASSERT_TRUE(
              scene.intersect(T.translation(), T.linear() * m.unproject(Eigen::Vector2d(u, v)).normalized(), t));
          ++checked;
          if (r.material != t.material)
            ++other_surface;
          else
            max_dt = std::max(max_dt, std::abs(r.t - t.t));
        }
      }
    }
  }
  EXPECT_GT(checked, 100000);
  // Only rays grazing a silhouette within float precision may differ
  // (measured: 1 of 4.7 million pixels on the demo clip).
  EXPECT_LE(other_surface, checked / 100000 + 1);
  EXPECT_LT(max_dt, 1e-4);  // metres
}

TEST(SynthRender, MarkerIsDrawnWhereTheCalibrationProjectsIt) {
  SyntheticWorld world(shortConfig());
  const StereoCalibration& cal = world.calibration();
  const int64_t t_ns = world.frameStamps()[4];
  const double t_s = world.toSeconds(t_ns);
  // Markers in front of cam0, towards the image corners (where distortion is
  // largest), closer than the scene's clearance so no object can hide them.
  const Eigen::Isometry3d T_W_C0 = world.T_W_C(0, t_s);
  const std::vector<Eigen::Vector3d> p_C0s = {
      {0.0, 0.0, 0.4}, {-0.25, -0.17, 0.42}, {0.22, 0.15, 0.38}, {0.15, -0.2, 0.4}};
  for (const Eigen::Vector3d& p_C0 : p_C0s) {
    MarkerSphere m;
    m.center_W = T_W_C0 * p_C0;
    m.radius_m = 0.005;
    m.reflectance = 1000.0f;  // far brighter than any surface
    world.mutableScene().clearMarkers();
    world.mutableScene().addMarker(m);
    for (int cam = 0; cam < 2; ++cam) {
      const cv::Mat sig = world.renderSignal(cam, t_ns, 1.0);
      const CameraModel& model = cam == 0 ? cal.cam0.model : cal.cam1.model;
      const auto uv = model.project(world.T_W_C(cam, t_s).inverse() * m.center_W);
      ASSERT_TRUE(uv.has_value());
      double su = 0, sv = 0, sw = 0;
      for (int v = 0; v < sig.rows; ++v)
        for (int u = 0; u < sig.cols; ++u) {
          const float s = sig.at<float>(v, u);
          if (s > 2000.0f) su += u, sv += v, sw += 1.0;
        }
      ASSERT_GT(sw, 3.0) << "marker not visible, cam " << cam;
      const Eigen::Vector2d c(su / sw, sv / sw);
      EXPECT_LT((c - *uv).norm(), 0.5) << "cam " << cam << " projected " << uv->transpose() << " drawn "
                                       << c.transpose();
    }
  }
}

}  // namespace
}  // namespace lmsckf::synth
