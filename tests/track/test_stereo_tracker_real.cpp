// StereoTracker on real EuRoC V1_01 frames (MAV standing still): stereo
// matches agree with the real calibration's epipolar geometry and tracks stay
// put. Bundled excerpt always; the 95-frame shared set when present.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <filesystem>
#include <iostream>
#include <map>

#include "common/test_paths.h"
#include "dataset/euroc_dataset.h"
#include "track/stereo_geometry.h"
#include "track/stereo_tracker.h"

using namespace lmsckf;

namespace {

struct RunResult {
  std::vector<double> epipolar_px;    ///< every stereo match of every frame
  std::vector<double> drift_px;       ///< |uv_last - uv_first| of tracks alive over the whole run
  std::vector<double> residual_px;    ///< the same after removing the best-fit common rotation
  double common_rotation_deg = 0.0;   ///< that rotation's angle
  std::vector<double> prediction_px;  ///< per-frame median gyro-prediction error
  int frames = 0, mono_frames = 0, min_stereo = 1 << 30;
  // Landmark check: frames it ran, its per-frame median residual, what it removed.
  int landmark_frames = 0, landmark_rejected = 0, stereo_total = 0;
  std::vector<double> landmark_residual_px;
};

RunResult runOver(const std::string& dir, size_t max_frames) {
  const EurocDataset ds = EurocDataset::open(dir);
  track::StereoTracker tracker(ds.calibration(), track::TrackerConfig{});
  // Ground-truth gyro bias at the start of V1_01 (shared/data/README.md): the
  // MAV is still, so only the bias would rotate the prediction.
  GyroBiasEstimate b;
  b.valid = true;
  b.bias_radps = Eigen::Vector3d(-0.00225, 0.02154, 0.07703);
  tracker.setGyroBias(b);
  const StereoCalibration& c = ds.calibration();
  const Eigen::Isometry3d T = c.T_C1_C0();
  const Eigen::Matrix3d E = track::essentialMatrix(T.rotation(), T.translation());
  EurocPlayer player(ds);
  EurocPlayer::Event ev;
  RunResult r;
  std::map<uint64_t, Eigen::Vector2d> first, last;
  std::map<uint64_t, uint32_t> age;
  while (player.next(ev) && size_t(r.frames) < max_frames) {
    if (ev.kind == EurocPlayer::Event::Kind::kImu) {
      tracker.addImu(ev.imu);
      continue;
    }
    const FeatureFrame f = tracker.track(ev.stereo);
    const auto& st = tracker.lastStats();
    ++r.frames;
    if (!st.has_cam1) ++r.mono_frames;
    if (st.has_cam1) r.min_stereo = std::min(r.min_stereo, st.stereo_matched);
    if (st.prediction_error_px_median >= 0) r.prediction_px.push_back(st.prediction_error_px_median);
    r.landmark_frames += st.landmark_pose_trusted;
    if (st.landmark_pose_trusted) r.landmark_residual_px.push_back(st.landmark_residual_px_median);
    r.landmark_rejected += st.rejected_landmark_cam0 + st.rejected_landmark_cam1;
    r.stereo_total += st.stereo_matched;
    for (const auto& o : f.features) {
      if (o.has_cam1) r.epipolar_px.push_back(track::epipolarDistance(E, o.xy0_norm, o.xy1_norm) * c.cam1.model.fu());
      if (!first.count(o.id)) first[o.id] = o.uv0_px;
      last[o.id] = o.uv0_px;
      age[o.id] = o.age;
    }
  }
  // A still camera may still turn slowly (the gyro says ~1 mrad/s of residual
  // rate here); tracks "stay put" if they agree with one rigid rotation:
  // Kabsch fit of R with b_last = R b_first, then the pixel residuals.
  std::vector<uint64_t> whole;
  for (const auto& [id, a] : age)
    if (int(a) == r.frames) whole.push_back(id);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (uint64_t id : whole) {
    r.drift_px.push_back((last[id] - first[id]).norm());
    H += c.cam0.model.unproject(last[id]).normalized() * c.cam0.model.unproject(first[id]).normalized().transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1.0 : -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  r.common_rotation_deg = Eigen::AngleAxisd(R).angle() * 180.0 / M_PI;
  for (uint64_t id : whole) {
    const Eigen::Vector3d b = R * c.cam0.model.unproject(first[id]);
    r.residual_px.push_back((c.cam0.model.normalizedToPixel(b.head<2>() / b.z()) - last[id]).norm());
  }
  return r;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 1e9;
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

}  // namespace

TEST(StereoTrackerReal, BundledExcerptEpipolarAndStaticTracks) {
  const std::string dir = test::testDataDir() + "/euroc_v101_excerpt";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " not bundled";
  const RunResult r = runOver(dir, 100);
  ASSERT_GE(r.frames, 5);
  ASSERT_GT(r.epipolar_px.size(), 200u);
  EXPECT_LE(quantile(r.epipolar_px, 0.5), 0.5);  // issue 6 target
  EXPECT_LE(quantile(r.epipolar_px, 0.95), 2.0);
  ASSERT_GT(r.drift_px.size(), 30u);
  EXPECT_LT(quantile(r.drift_px, 0.5), 0.2);  // a still MAV: tracks stay put
  EXPECT_LT(quantile(r.drift_px, 0.95), 1.0);
  // With the bias removed the gyro predicts a still camera.
  EXPECT_LT(quantile(r.prediction_px, 0.5), 0.2);
  EXPECT_GE(r.min_stereo, 40);
}

TEST(StereoTrackerReal, SharedMicroSequenceEpipolarAndStaticTracks) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const std::string dir = shared + "/euroc_v101_micro";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " absent";
  const RunResult r = runOver(dir, 95);
  ASSERT_EQ(r.frames, 95);
  EXPECT_LE(quantile(r.epipolar_px, 0.5), 0.5);
  EXPECT_LE(quantile(r.epipolar_px, 0.95), 2.0);
  ASSERT_GT(r.drift_px.size(), 20u);
  // 4.7 s of a still MAV: raw drift is the slow common rotation; what is left
  // after removing it is tracking error and must be sub-pixel.
  EXPECT_LT(r.common_rotation_deg, 0.5);
  EXPECT_LT(quantile(r.residual_px, 0.5), 0.3);
  EXPECT_LT(quantile(r.residual_px, 0.95), 1.0);
  std::cout << "micro: " << r.frames << " frames, drift median " << quantile(r.drift_px, 0.5) << " px, common rotation "
            << r.common_rotation_deg << " deg, residual median " << quantile(r.residual_px, 0.5) << " px, p95 "
            << quantile(r.residual_px, 0.95) << " px, epipolar median " << quantile(r.epipolar_px, 0.5) << " px\n";
  EXPECT_LT(quantile(r.prediction_px, 0.5), 0.2);
  // The landmark check runs on real images (pose trusted from the second
  // frame on), its landmarks reproject within a fraction of a pixel, and it
  // removes only a small share of the stereo observations (measured: 94
  // frames, 0.07 px, 2.0 %).
  EXPECT_GE(r.landmark_frames, 90);
  EXPECT_LT(quantile(r.landmark_residual_px, 0.5), 0.2);
  EXPECT_LT(double(r.landmark_rejected), 0.04 * r.stereo_total);
  std::cout << "landmark check: " << r.landmark_frames << " frames, residual median "
            << quantile(r.landmark_residual_px, 0.5) << " px, removed " << r.landmark_rejected << " of "
            << r.stereo_total << " stereo observations\n";
}
