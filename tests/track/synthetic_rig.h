#pragma once
// Test fixtures: a distortion-free stereo rig whose cameras are rotated with
// respect to the IMU (so the camera-IMU conjugation of the gyro prior is
// exercised), and a corner-rich procedural texture.
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>
#include <random>

#include "dataset/calibration.h"

namespace lmsckf::test {

inline StereoCalibration pinholeRig(int width = 752, int height = 480) {
  StereoCalibration c;
  const Eigen::Vector4d k(460.0, 458.0, 370.0, 245.0);
  c.cam0.name = "cam0";
  c.cam1.name = "cam1";
  c.cam0.model = CameraModel(width, height, k, DistortionModel::kRadialTangential, Eigen::Vector4d::Zero());
  c.cam1.model = c.cam0.model;
  // EuRoC-like mounting: camera z forward = body x, roughly.
  Eigen::Matrix3d R_B_C;
  R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  c.cam0.T_B_C.linear() = R_B_C;
  c.cam1.T_B_C.linear() = R_B_C;
  c.cam1.T_B_C.translation() = R_B_C * Eigen::Vector3d(0.11, 0.0, 0.0);  // 11 cm baseline along cam x
  return c;
}

/// Blobs at several scales plus fine noise, blurred: many strong, unique corners.
inline cv::Mat proceduralTexture(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat img(height, width, CV_8UC1, cv::Scalar(110));
  std::uniform_int_distribution<int> ux(0, width - 1), uy(0, height - 1), ug(0, 255), ur(3, 18);
  for (int k = 0; k < 1500; ++k) {
    const int y = uy(rng);  // y before x: see synth::drawVector2
    const cv::Point c(ux(rng), y);
    const int r = ur(rng);
    if (k % 2)
      cv::circle(img, c, r, cv::Scalar(ug(rng)), cv::FILLED);
    else
      cv::rectangle(img, cv::Rect(c.x, c.y, r, r + 3), cv::Scalar(ug(rng)), cv::FILLED);
  }
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  return img;
}

/// `tex` at half contrast (no clipping), shifted left by shift_px, plus
/// white noise blurred by blur_px and scaled to a total sigma of `sigma` grey
/// levels (the low-pass noise the enhancer's denoising leaves); seed: cv::theRNG.
inline cv::Mat withLowPassNoise(const cv::Mat& tex, double shift_px, double sigma, double blur_px, unsigned seed) {
  cv::Mat t;
  tex.convertTo(t, CV_32F, 0.5, 64.0);
  if (shift_px != 0.0) {
    const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, -shift_px, 0, 1, 0);
    cv::warpAffine(t, t, M, t.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  }
  if (sigma > 0.0) {
    cv::Mat f(t.size(), CV_32F);
    cv::theRNG().state = seed;
    cv::randn(f, 0.0, 1.0);
    cv::GaussianBlur(f, f, cv::Size(0, 0), blur_px);
    cv::Scalar m, sd;
    cv::meanStdDev(f, m, sd);
    t += f * (sigma / sd[0]);
  }
  cv::Mat out;
  t.convertTo(out, CV_8U);
  return out;
}

/// Homography of a pure rotation for a pinhole model: u_cur = K R_cur_prev K^-1 u_prev.
inline cv::Mat rotationHomography(const CameraModel& m, const Eigen::Matrix3d& R_cur_prev) {
  Eigen::Matrix3d K;
  K << m.fu(), 0, m.cu(), 0, m.fv(), m.cv(), 0, 0, 1;
  const Eigen::Matrix3d H = K * R_cur_prev * K.inverse();
  cv::Mat Hc(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hc.at<double>(r, c) = H(r, c);
  return Hc;
}

}  // namespace lmsckf::test
