// StereoTracker on synthetic images with known motion: a pure rotation
// (image warped by the homography K R K^-1, points at infinity), mono
// continuation, IMU gaps and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "common/error.h"
#include "common/math.h"
#include "synthetic_rig.h"
#include "track/grid_detector.h"
#include "track/stereo_tracker.h"

using namespace lmsckf;
using lmsckf::track::StereoTracker;
using lmsckf::track::TrackerConfig;
using lmsckf::track::TrackerStats;

namespace {

constexpr int64_t kT0 = 1'000'000'000;
constexpr int64_t kDt = 50'000'000;  // 20 Hz

struct RotationScene {
  StereoCalibration calib = test::pinholeRig();
  cv::Mat texture = test::proceduralTexture(752, 480, 11);
  Eigen::Vector3d w_C0_radps{0.2, 0.9, 0.3};  // about 3 degrees in 50 ms

  Eigen::Matrix3d R_C1_C0() const { return calib.T_C1_C0().rotation(); }
  /// Rotation of cam0 at frame k relative to frame 0: R_Ck_C0 = exp(-w k dt).
  Eigen::Matrix3d R_Ck_C0first(int k) const { return expSO3(-w_C0_radps * (k * kDt * 1e-9)); }
  cv::Mat warp(const Eigen::Matrix3d& R) const {
    cv::Mat out;
    cv::warpPerspective(texture, out, test::rotationHomography(calib.cam0.model, R), texture.size(), cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, cv::Scalar(110));
    return out;
  }
  StereoImages frame(int k, bool with_cam1 = true) const {
    StereoImages s;
    s.t_ns = kT0 + k * kDt;
    s.cam0 = warp(R_Ck_C0first(k));
    if (with_cam1) s.cam1 = warp(R_C1_C0() * R_Ck_C0first(k));
    return s;
  }
  void feedImu(StereoTracker& t, int64_t from_ns, int64_t to_ns) const {
    const Eigen::Vector3d w_I = calib.T_C0_I().rotation().transpose() * w_C0_radps;
    for (int64_t ts = from_ns; ts <= to_ns; ts += 5'000'000) {
      ImuSample s;
      s.t_ns = ts;
      s.gyro_radps = w_I;
      t.addImu(s);
    }
  }
  /// True pixel in frame k of a point seen at uv in frame 0 (cam0).
  Eigen::Vector2d truthPixel(const Eigen::Vector2d& uv0, int k) const {
    const Eigen::Vector3d b = R_Ck_C0first(k) * calib.cam0.model.pixelToNormalized(uv0).homogeneous();
    return calib.cam0.model.normalizedToPixel(b.head<2>() / b.z());
  }
};

/// One frame whose right image is an unrelated texture: every stereo match is
/// false; new features are kept without one, so the stereo tests alone decide.
TrackerStats statsWithUnrelatedRightImage(const RotationScene& sc, TrackerConfig cfg) {
  cfg.require_stereo_for_new = false;
  StereoTracker tracker(sc.calib, cfg);
  StereoImages s = sc.frame(0);
  s.cam1 = test::proceduralTexture(752, 480, 99);
  tracker.track(s);
  return tracker.lastStats();
}

double median(std::vector<double> v) {
  if (v.empty()) return 1e9;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST(StereoTrackerSynthetic, GyroPredictionMatchesPureRotation) {
  const RotationScene sc;
  StereoTracker tracker(sc.calib, TrackerConfig{});
  sc.feedImu(tracker, kT0 - 20'000'000, kT0 + 3 * kDt);
  const FeatureFrame f0 = tracker.track(sc.frame(0));
  ASSERT_GT(f0.features.size(), 150u);
  EXPECT_GT(tracker.lastStats().stereo_matched, 150);
  std::map<uint64_t, Eigen::Vector2d> first;
  for (const auto& f : f0.features) first[f.id] = f.uv0_px;

  for (int k = 1; k <= 2; ++k) {
    const FeatureFrame fk = tracker.track(sc.frame(k));
    const auto& st = tracker.lastStats();
    EXPECT_TRUE(st.prior_used);
    EXPECT_FALSE(st.imu_gap);
    EXPECT_NEAR(st.prior_rotation_deg, sc.w_C0_radps.norm() * 0.05 * 180 / M_PI, 1e-6);
    // The prediction lands where KLT finds the feature (only interpolation
    // and KLT noise left), while the motion itself is ~24 px.
    EXPECT_LT(st.prediction_error_px_median, 0.15) << "frame " << k;
    std::vector<double> err;
    for (const auto& f : fk.features) {
      if (!first.count(f.id)) continue;
      EXPECT_EQ(f.age, uint32_t(k + 1));
      err.push_back((f.uv0_px - sc.truthPixel(first[f.id], k)).norm());
    }
    ASSERT_GT(err.size(), 120u);
    EXPECT_LT(median(err), 0.25);  // bilinear warp + KLT, accumulated over k frames
    EXPECT_LT(*std::max_element(err.begin(), err.end()), 1.0);
    EXPECT_GT(st.stereo_matched, 120);
    EXPECT_LT(st.stereo_epipolar_px_median, 0.1);
    // Nothing is an outlier in a pure rotation.
    EXPECT_LE(st.rejected_ransac_cam0 + st.rejected_forward_backward, 2);
  }
}

TEST(StereoTrackerSynthetic, ImuGapMeansNoPriorFlaggedAndTrackingContinues) {
  const RotationScene sc;
  StereoTracker tracker(sc.calib, TrackerConfig{});
  tracker.track(sc.frame(0));  // no IMU at all yet
  const FeatureFrame f1 = tracker.track(sc.frame(1));
  const auto& st = tracker.lastStats();
  EXPECT_FALSE(st.prior_used);
  EXPECT_TRUE(st.imu_gap);
  EXPECT_GT(st.prediction_error_px_median, 15.0);  // prediction = last position: the whole motion
  EXPECT_GT(st.tracked, 100);                      // the pyramid still finds them
  // IMU arriving again restores the prior.
  sc.feedImu(tracker, kT0 + kDt, kT0 + 2 * kDt);
  tracker.track(sc.frame(2));
  EXPECT_TRUE(tracker.lastStats().prior_used);
  EXPECT_FALSE(tracker.lastStats().imu_gap);
  (void)f1;
}

TEST(StereoTrackerSynthetic, MissingRightImageContinuesMono) {
  const RotationScene sc;
  StereoTracker tracker(sc.calib, TrackerConfig{});
  sc.feedImu(tracker, kT0 - 20'000'000, kT0 + 3 * kDt);
  const FeatureFrame f0 = tracker.track(sc.frame(0));
  const FeatureFrame f1 = tracker.track(sc.frame(1, /*with_cam1=*/false));
  const auto& st = tracker.lastStats();
  EXPECT_FALSE(st.has_cam1);
  EXPECT_EQ(st.stereo_matched, 0);
  ASSERT_GT(f1.features.size(), 100u);
  for (const auto& f : f1.features) EXPECT_FALSE(f.has_cam1);
  std::set<uint64_t> ids0;
  for (const auto& f : f0.features) ids0.insert(f.id);
  size_t continued = 0;
  for (const auto& f : f1.features) continued += ids0.count(f.id);
  EXPECT_GT(continued, 0.8 * f0.features.size());  // the rest rotated out of view
  // The right image comes back: stereo again for the same tracks.
  const FeatureFrame f2 = tracker.track(sc.frame(2));
  EXPECT_TRUE(tracker.lastStats().has_cam1);
  EXPECT_GT(tracker.lastStats().stereo_matched, 120);
  (void)f2;
}

TEST(StereoTrackerSynthetic, BadInputThrowsInputError) {
  const RotationScene sc;
  StereoTracker tracker(sc.calib, TrackerConfig{});
  StereoImages s = sc.frame(0);
  StereoImages wrong_size = s;
  cv::resize(s.cam0, wrong_size.cam0, cv::Size(640, 480));
  EXPECT_THROW(tracker.track(wrong_size), InputError);
  StereoImages wrong_type = s;
  s.cam0.convertTo(wrong_type.cam0, CV_32F);
  EXPECT_THROW(tracker.track(wrong_type), InputError);
  StereoImages no_left = s;
  no_left.cam0 = cv::Mat();
  EXPECT_THROW(tracker.track(no_left), InputError);
  StereoImages bad_right = s;
  bad_right.cam1 = cv::Mat(100, 100, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(tracker.track(bad_right), InputError);
  tracker.track(s);
  EXPECT_THROW(tracker.track(s), InputError);  // same stamp again
  StereoCalibration broken = sc.calib;
  broken.cam1.model = CameraModel();
  EXPECT_THROW(StereoTracker(broken, TrackerConfig{}), InputError);
  TrackerConfig bad_cfg;
  bad_cfg.grid_min_per_cell = 50;
  EXPECT_THROW(StereoTracker(sc.calib, bad_cfg), ConfigError);
}

TEST(StereoTrackerSynthetic, GridBudgetAndMaxFeaturesHold) {
  const RotationScene sc;
  TrackerConfig cfg;
  cfg.max_features = 60;
  cfg.grid_max_per_cell = 5;
  cfg.grid_min_per_cell = 3;
  StereoTracker tracker(sc.calib, cfg);
  sc.feedImu(tracker, kT0 - 20'000'000, kT0 + 3 * kDt);
  for (int k = 0; k < 3; ++k) {
    const FeatureFrame f = tracker.track(sc.frame(k));
    EXPECT_LE(int(f.features.size()), 60);
    std::map<int, int> per_cell;
    const lmsckf::track::GridLayout g(752, 480, cfg.grid_rows, cfg.grid_cols);
    for (const auto& o : f.features) ++per_cell[g.cellOf(cv::Point2f(float(o.uv0_px.x()), float(o.uv0_px.y())))];
    for (const auto& [cell, n] : per_cell) EXPECT_LE(n, 5) << "cell " << cell;
    std::set<uint64_t> ids;
    for (const auto& o : f.features) EXPECT_TRUE(ids.insert(o.id).second);
  }
}

// A light ramp (each frame 35 % darker, like the synthetic dark episodes'
// 0.4 s ramps at 20 Hz): with gain compensation KLT tracks as in constant
// light; the appearance checks are gain-invariant and reject almost nothing.
TEST(StereoTrackerSynthetic, LightRampIsGainCompensated) {
  const RotationScene sc;
  auto ramp = [&](int k) {
    StereoImages s = sc.frame(k);
    const double g = std::pow(0.65, k);
    s.cam0.convertTo(s.cam0, -1, g, 0.0);
    s.cam1.convertTo(s.cam1, -1, g, 0.0);
    return s;
  };
  auto run = [&](bool compensate, std::vector<double>& err, int& zncc_rejected) {
    TrackerConfig cfg;
    cfg.klt_gain_compensation = compensate;
    StereoTracker tracker(sc.calib, cfg);
    sc.feedImu(tracker, kT0 - 20'000'000, kT0 + 4 * kDt);
    std::map<uint64_t, Eigen::Vector2d> first;
    for (const auto& f : tracker.track(ramp(0)).features) first[f.id] = f.uv0_px;
    zncc_rejected = 0;
    for (int k = 1; k <= 3; ++k) {
      const FeatureFrame fk = tracker.track(ramp(k));
      EXPECT_EQ(tracker.lastStats().gain_compensated, compensate);
      zncc_rejected += tracker.lastStats().rejected_zncc_temporal + tracker.lastStats().rejected_birth_drift;
      for (const auto& f : fk.features)
        if (first.count(f.id) && k == 3) err.push_back((f.uv0_px - sc.truthPixel(first[f.id], k)).norm());
    }
  };
  std::vector<double> err_on, err_off;
  int rej_on = 0, rej_off = 0;
  run(true, err_on, rej_on);
  run(false, err_off, rej_off);
  ASSERT_GT(err_on.size(), 120u);
  EXPECT_LT(median(err_on), 0.25);
  EXPECT_LT(*std::max_element(err_on.begin(), err_on.end()), 1.0);
  EXPECT_LE(rej_on, 6);  // of ~170 tracks: the darkest frame is 27 % of the first
  // Without compensation the same ramp costs tracks or accuracy.
  EXPECT_TRUE(err_off.size() < err_on.size() || median(err_off) > median(err_on));
}

// A right image of unrelated texture: whatever KLT settles on along the
// epipolar band is not the left patch; the ZNCC test rejects it.
TEST(StereoTrackerSynthetic, StereoZnccRejectsUnrelatedRightImage) {
  const RotationScene sc;
  auto count = [&](double min_zncc, int& rejected) {
    TrackerConfig cfg;
    cfg.stereo_min_zncc = min_zncc;
    cfg.stereo_new_min_gradient_zncc = 0.0;  // only the ZNCC test decides
    const TrackerStats st = statsWithUnrelatedRightImage(sc, cfg);
    rejected = st.rejected_zncc_stereo;
    return st.stereo_matched;
  };
  int rej_on = 0, rej_off = 0;
  const int on = count(0.9, rej_on), off = count(0.0, rej_off);
  EXPECT_EQ(rej_off, 0);
  EXPECT_GT(off, 5);  // false matches inside the 2 px epipolar band
  EXPECT_LE(on, 2);
  EXPECT_GE(rej_on, off - 2);
}

// A dim, very noisy frame (an enhanced dark frame: sigma 25 grey on a texture
// of a few tens): corners whose patch is mostly noise are not born when
// new_min_signal_share asks for signal, and the noise estimate says why.
TEST(StereoTrackerSynthetic, NoisyCornersAreNotBorn) {
  const RotationScene sc;
  StereoImages s = sc.frame(0);
  cv::RNG rng(5);
  for (cv::Mat* img : {&s.cam0, &s.cam1}) {
    cv::Mat f, noise(img->size(), CV_32FC1);
    img->convertTo(f, CV_32FC1, 0.3, 90.0);  // 30 % contrast
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 25.0);
    cv::Mat(f + noise).convertTo(*img, CV_8UC1);
  }
  auto run = [&](double share, TrackerStats& st) {
    TrackerConfig cfg;
    cfg.new_min_signal_share = share;
    cfg.require_stereo_for_new = false;  // only the birth test decides
    StereoTracker tracker(sc.calib, cfg);
    tracker.track(s);
    st = tracker.lastStats();
  };
  TrackerStats strict, off;
  run(0.8, strict);
  run(0.0, off);
  EXPECT_NEAR(strict.noise_sigma_cam0, 25.0, 4.0);
  EXPECT_EQ(off.rejected_noisy_new, 0);
  EXPECT_GT(strict.rejected_noisy_new, off.new_features / 2);
  EXPECT_LT(strict.new_features, off.new_features);
}

// The left-right check (off by default): with the ZNCC test off, matches of an
// unrelated right image pass the epipolar band; tracked back into cam0 they
// do not return to their corners.
TEST(StereoTrackerSynthetic, LeftRightCheckRejectsUnrelatedRightImage) {
  const RotationScene sc;
  auto count = [&](double lr_px) {
    TrackerConfig cfg;
    cfg.stereo_min_zncc = 0.0;
    cfg.stereo_new_min_gradient_zncc = 0.0;
    cfg.stereo_new_lr_check_px = lr_px;
    return statsWithUnrelatedRightImage(sc, cfg).stereo_matched;
  };
  const int off = count(0.0), on = count(0.5);
  EXPECT_GT(off, 5);
  EXPECT_LE(on, off / 3);
  // The same rig with the true right image keeps its matches.
  TrackerConfig cfg;
  cfg.stereo_new_lr_check_px = 0.5;
  StereoTracker tracker(sc.calib, cfg);
  tracker.track(sc.frame(0));
  EXPECT_GT(tracker.lastStats().stereo_matched, 120);
}

// The gradient test of a new feature's first match (off by default): with the
// ZNCC test off, matches of an unrelated right image pass the epipolar band;
// their derivatives along the epipolar line do not correlate. The true right
// image keeps its matches.
TEST(StereoTrackerSynthetic, GradientTestRejectsUnrelatedRightImage) {
  const RotationScene sc;
  auto run = [&](double min_gradient_zncc) {
    TrackerConfig cfg;
    cfg.stereo_min_zncc = 0.0;
    cfg.stereo_new_min_gradient_zncc = min_gradient_zncc;
    // KLT's matches from the infinity seed: the epipolar search would hand the test the line's best
    // look-alikes instead (it keeps 4 of 13, the search's own test is test_epipolar_search.cpp).
    cfg.stereo_search.level = 0;
    return statsWithUnrelatedRightImage(sc, cfg);
  };
  const TrackerStats off = run(0.0), on = run(0.6);
  EXPECT_GT(off.stereo_matched, 5);
  EXPECT_EQ(off.rejected_gradient_stereo, 0);
  EXPECT_LE(on.stereo_matched, 2);
  EXPECT_GE(on.rejected_gradient_stereo, off.stereo_matched - 2);
  StereoTracker tracker(sc.calib, TrackerConfig{});
  tracker.track(sc.frame(0));
  EXPECT_GT(tracker.lastStats().stereo_matched, 120);
  EXPECT_LE(tracker.lastStats().rejected_gradient_stereo, 3);
}
