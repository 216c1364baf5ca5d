#include "synth/texture.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lmsckf::synth {

MipTexture::MipTexture(const cv::Mat& image, std::string name, double smoothing_texels) : name_(std::move(name)) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  } else {
    grey = image;
  }
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  const int side = std::min(grey.cols, grey.rows);
  cv::Mat sq = grey(cv::Rect((grey.cols - side) / 2, (grey.rows - side) / 2, side, side));
  cv::Mat l0;
  cv::resize(sq, l0, cv::Size(kSize, kSize), 0, 0, side >= kSize ? cv::INTER_AREA : cv::INTER_CUBIC);
  if (smoothing_texels > 0.0)
    cv::GaussianBlur(l0, l0, cv::Size(0, 0), smoothing_texels, smoothing_texels, cv::BORDER_REFLECT);
  mean_ = static_cast<float>(cv::mean(l0)[0] / 255.0);
  levels_.push_back(l0);
  while (levels_.back().cols > 1) {
    cv::Mat next;
    cv::resize(levels_.back(), next, cv::Size(levels_.back().cols / 2, levels_.back().rows / 2), 0, 0, cv::INTER_AREA);
    levels_.push_back(next);
  }
}

float MipTexture::bilinear(int level, double x, double y) const {
  const cv::Mat& m = levels_[level];
  const int n = m.cols, mask = 2 * n - 1;
  const double fx = std::floor(x), fy = std::floor(y);
  const float ax = static_cast<float>(x - fx), ay = static_cast<float>(y - fy);
  // Mirrored repeat: index modulo 2n, reflected in the upper half.
  auto wrap = [&](long long i) {
    int k = static_cast<int>(i & mask);
    return k < n ? k : mask - k;
  };
  const long long ix = static_cast<long long>(fx), iy = static_cast<long long>(fy);
  const int x0 = wrap(ix), x1 = wrap(ix + 1), y0 = wrap(iy), y1 = wrap(iy + 1);
  const uint8_t* r0 = m.ptr<uint8_t>(y0);
  const uint8_t* r1 = m.ptr<uint8_t>(y1);
  const float top = r0[x0] + ax * (static_cast<float>(r0[x1]) - r0[x0]);
  const float bot = r1[x0] + ax * (static_cast<float>(r1[x1]) - r1[x0]);
  return (top + ay * (bot - top)) * (1.0f / 255.0f);
}

float MipTexture::sample(double u, double v, double footprint_texels) const {
  const int last = static_cast<int>(levels_.size()) - 1;
  // Piecewise-linear log2 (exponent + mantissa - 1, error < 0.09 level): the
  // exact level matters little, the cost of std::log2 per pixel does.
  double lod = 0.0;
  if (footprint_texels > 1.0) {
    int e = 0;
    const double m = std::frexp(footprint_texels, &e);  // m in [0.5, 1)
    lod = (e - 1) + (2.0 * m - 1.0);
  }
  const int l0 = std::min(static_cast<int>(lod), last);
  const float frac = l0 >= last ? 0.0f : static_cast<float>(lod - l0);
  auto at = [&](int l) {
    const double n = static_cast<double>(kSize >> l);
    return bilinear(l, u * n - 0.5, v * n - 0.5);
  };
  const float a = at(l0);
  return frac > 0.0f ? a + frac * (at(l0 + 1) - a) : a;
}

namespace {

bool isImageFile(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

}  // namespace

std::vector<std::string> textureFiles(const std::string& spec) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  size_t begin = 0;
  while (begin <= spec.size()) {
    const size_t end = std::min(spec.find(':', begin), spec.size());
    const std::string entry = spec.substr(begin, end - begin);
    begin = end + 1;
    if (entry.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(entry, ec)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(entry, ec))
        if (isImageFile(e.path())) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) out.push_back(f.string());
    } else if (fs::is_regular_file(entry, ec) && isImageFile(entry)) {
      out.push_back(entry);
    }
  }
  return out;
}

TextureBank TextureBank::load(const std::string& spec, uint64_t seed, double smoothing_texels) {
  namespace fs = std::filesystem;
  TextureBank bank;
  for (const std::string& f : textureFiles(spec)) {
    const cv::Mat img = cv::imread(f, cv::IMREAD_GRAYSCALE);
    if (img.empty() || img.cols < 16 || img.rows < 16) continue;  // unreadable: skip, never fail
    bank.textures_.emplace_back(img, fs::path(f).filename().string(), smoothing_texels);
  }
  if (bank.textures_.empty()) return procedural(seed);
  return bank;
}

TextureBank TextureBank::procedural(uint64_t seed, int count) {
  TextureBank bank;
  bank.procedural_ = true;
  cv::RNG rng(seed * 2654435761ULL + 12345ULL);
  const int n = MipTexture::kSize;
  for (int i = 0; i < count; ++i) {
    // Multi-octave value noise plus drawn shapes: corners and blobs to track.
    cv::Mat acc = cv::Mat::zeros(n, n, CV_32F);
    double amp = 1.0;
    for (int cells = 4; cells <= 128; cells *= 2, amp *= 0.6) {
      cv::Mat small(cells, cells, CV_32F), up;
      rng.fill(small, cv::RNG::UNIFORM, 0.0, 1.0);
      cv::resize(small, up, cv::Size(n, n), 0, 0, cv::INTER_CUBIC);
      acc += amp * up;
    }
    cv::normalize(acc, acc, 40, 200, cv::NORM_MINMAX);
    cv::Mat img;
    acc.convertTo(img, CV_8U);
    const int shapes = 30 + (i % 3) * 20;
    for (int s = 0; s < shapes; ++s) {
      const int cy = rng.uniform(0, n);  // y first (drawVector2)
      const cv::Point c(rng.uniform(0, n), cy);
      const int r = rng.uniform(4, 40);
      const cv::Scalar col(rng.uniform(0, 255));
      if ((i + s) % 2 == 0) {
        cv::rectangle(img, cv::Rect(c.x, c.y, r, rng.uniform(4, 40)), col, cv::FILLED, cv::LINE_AA);
      } else {
        cv::circle(img, c, r / 2, col, cv::FILLED, cv::LINE_AA);
      }
    }
    bank.textures_.emplace_back(img, "procedural_" + std::to_string(i));
  }
  return bank;
}

}  // namespace lmsckf::synth
