// Camera models against OpenCV's own projection (cv::projectPoints for
// radial-tangential, cv::fisheye::projectPoints for equidistant).
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "dataset/calibration.h"
#include "synth/random.h"

namespace lmsckf {
namespace {

std::vector<Eigen::Vector3d> randomPointsInView(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-0.7, 0.7), z(0.5, 8.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double depth = z(rng);
    const double y = xy(rng) * 0.6 * depth;  // y before x: see synth::drawVector3
    pts.emplace_back(xy(rng) * depth, y, depth);
  }
  return pts;
}

TEST(CameraModel, RadTanMatchesOpenCvProjectPoints) {
  const CameraModel cam = eurocDefaultCalibration().cam0.model;
  const auto pts = randomPointsInView(200, 1);
  std::vector<cv::Point3d> obj;
  for (const auto& p : pts) obj.emplace_back(p.x(), p.y(), p.z());
  const cv::Matx33d K(cam.fu(), 0, cam.cu(), 0, cam.fv(), cam.cv(), 0, 0, 1);
  const cv::Vec4d D(cam.distortion()(0), cam.distortion()(1), cam.distortion()(2), cam.distortion()(3));
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, img);
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto uv = cam.project(pts[i]);
    ASSERT_TRUE(uv.has_value());
    EXPECT_NEAR(uv->x(), img[i].x, 1e-9);
    EXPECT_NEAR(uv->y(), img[i].y, 1e-9);
  }
}

TEST(CameraModel, EquidistantMatchesOpenCvFisheye) {
  const Eigen::Vector4d k(380.0, 381.0, 376.0, 240.0);
  const Eigen::Vector4d d(-0.01, 0.02, -0.005, 0.001);
  const CameraModel cam(752, 480, k, DistortionModel::kEquidistant, d);
  const auto pts = randomPointsInView(200, 2);
  std::vector<cv::Point3d> obj;
  for (const auto& p : pts) obj.emplace_back(p.x(), p.y(), p.z());
  const cv::Matx33d K(k(0), 0, k(2), 0, k(1), k(3), 0, 0, 1);
  std::vector<cv::Point2d> img;
  cv::fisheye::projectPoints(obj, img, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Vec4d(d(0), d(1), d(2), d(3)));
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto uv = cam.project(pts[i]);
    ASSERT_TRUE(uv.has_value());
    EXPECT_NEAR(uv->x(), img[i].x, 1e-8);
    EXPECT_NEAR(uv->y(), img[i].y, 1e-8);
  }
}

TEST(CameraModel, UndistortInvertsDistortAndAgreesWithOpenCv) {
  const CameraModel cam = eurocDefaultCalibration().cam1.model;
  const cv::Matx33d K(cam.fu(), 0, cam.cu(), 0, cam.fv(), cam.cv(), 0, 0, 1);
  const cv::Vec4d D(cam.distortion()(0), cam.distortion()(1), cam.distortion()(2), cam.distortion()(3));
  std::vector<cv::Point2d> px, und;
  for (int v = 0; v < 480; v += 40)
    for (int u = 0; u < 752; u += 40) px.emplace_back(u, v);
  cv::undistortPoints(px, und, K, D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (size_t i = 0; i < px.size(); ++i) {
    const Eigen::Vector2d uv(px[i].x, px[i].y);
    const Eigen::Vector2d xn = cam.pixelToNormalized(uv);
    EXPECT_LT((cam.normalizedToPixel(xn) - uv).norm(), 1e-6) << "pixel " << uv.transpose();
    // OpenCV's fixed-point iteration converges less tightly in the corners.
    EXPECT_NEAR(xn.x(), und[i].x, 2e-4);
    EXPECT_NEAR(xn.y(), und[i].y, 2e-4);
  }
}

TEST(CameraModel, DistortJacobianMatchesNumericalDerivative) {
  const CameraModel radtan = eurocDefaultCalibration().cam0.model;
  const CameraModel equi(752, 480, Eigen::Vector4d(380, 381, 376, 240), DistortionModel::kEquidistant,
                         Eigen::Vector4d(-0.01, 0.02, -0.005, 0.001));
  for (const CameraModel* cam : {&radtan, &equi}) {
    for (const Eigen::Vector2d& x :
         {Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(-0.6, 0.4), Eigen::Vector2d(0.01, 0.0)}) {
      const Eigen::Matrix2d J = cam->distortJacobian(x);
      Eigen::Matrix2d Jn;
      const double h = 1e-7;
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d dx = Eigen::Vector2d::Zero();
        dx(k) = h;
        Jn.col(k) = (cam->distort(x + dx) - cam->distort(x - dx)) / (2 * h);
      }
      EXPECT_LT((J - Jn).norm(), 1e-6) << toString(cam->distortionModel()) << " at " << x.transpose();
    }
  }
}

TEST(CameraModel, PointsBehindTheCameraDoNotProject) {
  const CameraModel cam = eurocDefaultCalibration().cam0.model;
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.1, 0.1, -1.0)).has_value());
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.1, 0.1, 0.0)).has_value());
}

TEST(Calibration, EurocStereoBaselineAndExtrinsics) {
  const StereoCalibration c = eurocDefaultCalibration();
  const Eigen::Isometry3d T = c.T_C1_C0();
  // The VI-sensor's stereo baseline is about 11 cm along the camera x axis.
  EXPECT_NEAR(T.translation().norm(), 0.1101, 5e-4);
  EXPECT_GT(std::abs(T.translation().x()), 0.109);
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle(), 0.01428, 2e-4);  // ~0.8 deg between the two cameras
  EXPECT_NEAR(c.imu.gyro_noise_density, 1.6968e-4, 1e-9);
}

}  // namespace
}  // namespace lmsckf
