#include "enhance/image_quality.h"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace lmsckf::enhance {
namespace {

void requireSameShape(const cv::Mat& a, const cv::Mat& b, const char* what) {
  if (a.empty() || b.empty()) throw InputError(what, "empty image");
  if (a.size() != b.size() || a.type() != b.type())
    throw InputError(what, "images differ in size or type (" + std::to_string(a.cols) + "x" + std::to_string(a.rows) +
                               " vs " + std::to_string(b.cols) + "x" + std::to_string(b.rows) + ")");
}

// imfilter(img, ones(f)/f^2, 'symmetric', 'same') then img(1:f:end, 1:f:end).
cv::Mat matlabBoxDownsample(const cv::Mat& img, int f) {
  const int c = (f + 1) / 2;  // MATLAB's kernel centre, 1-based: offsets -(c-1) .. f-c
  cv::Mat padded;
  cv::copyMakeBorder(img, padded, c - 1, f - c, c - 1, f - c, cv::BORDER_REFLECT);
  const int rows = (img.rows + f - 1) / f, cols = (img.cols + f - 1) / f;
  cv::Mat out(rows, cols, CV_64F);
  for (int r = 0; r < rows; ++r)
    for (int col = 0; col < cols; ++col) {
      double s = 0;
      for (int j = 0; j < f; ++j) {
        const double* p = padded.ptr<double>(r * f + j) + col * f;
        for (int i = 0; i < f; ++i) s += p[i];
      }
      out.at<double>(r, col) = s / (f * f);
    }
  return out;
}

}  // namespace

double meanSquaredError(const cv::Mat& a, const cv::Mat& b) {
  requireSameShape(a, b, "meanSquaredError");
  cv::Mat da, db;
  a.convertTo(da, CV_64F);
  b.convertTo(db, CV_64F);
  const double n = static_cast<double>(a.total()) * a.channels();
  return cv::norm(da, db, cv::NORM_L2SQR) / n;
}

double psnr(const cv::Mat& a, const cv::Mat& b, double peak) {
  const double m = meanSquaredError(a, b);
  if (m <= 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(peak * peak / m);
}

double ssim(const cv::Mat& a, const cv::Mat& b, const SsimOptions& opt) {
  requireSameShape(a, b, "ssim");
  if (a.channels() != 1) throw InputError("ssim", "expects single-channel images (use rgbToGrayMatlab)");
  cv::Mat x, y;
  a.convertTo(x, CV_64F);
  b.convertTo(y, CV_64F);
  if (opt.auto_downsample) {
    const int f = std::max(1, static_cast<int>(std::lround(std::min(a.rows, a.cols) / 256.0)));
    if (f > 1) {
      x = matlabBoxDownsample(x, f);
      y = matlabBoxDownsample(y, f);
    }
  }
  constexpr int kWin = 11, kHalf = 5;
  if (x.rows < kWin || x.cols < kWin) throw InputError("ssim", "image smaller than the 11x11 window");
  // fspecial('gaussian', 11, 1.5), separable, normalized to sum 1.
  cv::Mat g(kWin, 1, CV_64F);
  double sum = 0;
  for (int i = 0; i < kWin; ++i) sum += g.at<double>(i) = std::exp(-(i - kHalf) * (i - kHalf) / (2 * 1.5 * 1.5));
  g /= sum;
  auto filt = [&](const cv::Mat& m) {
    cv::Mat o;
    cv::sepFilter2D(m, o, CV_64F, g, g, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    return o(cv::Rect(kHalf, kHalf, m.cols - 2 * kHalf, m.rows - 2 * kHalf)).clone();  // 'valid'
  };
  const cv::Mat mu1 = filt(x), mu2 = filt(y);
  const cv::Mat mu1_sq = mu1.mul(mu1), mu2_sq = mu2.mul(mu2), mu12 = mu1.mul(mu2);
  const cv::Mat s1 = filt(x.mul(x)) - mu1_sq, s2 = filt(y.mul(y)) - mu2_sq, s12 = filt(x.mul(y)) - mu12;
  const double c1 = std::pow(opt.k1 * opt.dynamic_range, 2), c2 = std::pow(opt.k2 * opt.dynamic_range, 2);
  cv::Mat num = (2 * mu12 + c1).mul(2 * s12 + c2);
  cv::Mat den = (mu1_sq + mu2_sq + c1).mul(s1 + s2 + c2);
  cv::Mat map;
  cv::divide(num, den, map);
  return cv::mean(map)[0];
}

cv::Mat rgbToGrayMatlab(const cv::Mat& bgr8) {
  if (bgr8.type() != CV_8UC3) throw InputError("rgbToGrayMatlab", "expects an 8-bit 3-channel image");
  cv::Mat out(bgr8.size(), CV_8UC1);
  for (int y = 0; y < bgr8.rows; ++y) {
    const uint8_t* p = bgr8.ptr<uint8_t>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < bgr8.cols; ++x, p += 3) {
      const double v = 0.298936021293775 * p[2] + 0.587043074451121 * p[1] + 0.114020904255103 * p[0];
      o[x] = static_cast<uint8_t>(std::min(255.0, std::floor(v + 0.5)));
    }
  }
  return out;
}

}  // namespace lmsckf::enhance
