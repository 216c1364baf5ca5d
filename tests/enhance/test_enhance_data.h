#pragma once
// Real frames for the enhancement tests: the bundled EuRoC V1_01 excerpt
// (tests/data/euroc_v101_excerpt, always present) and helpers.
#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "common/test_paths.h"

namespace lmsckf::test {

/// Sorted PNG paths of cam0 or cam1 of the bundled excerpt.
inline std::vector<std::string> excerptImages(int cam) {
  const std::filesystem::path dir =
      std::filesystem::path(testDataDir()) / "euroc_v101_excerpt" / "mav0" / ("cam" + std::to_string(cam)) / "data";
  std::vector<std::string> out;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".png") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

/// The synthetic low light of docs/enhance.md: round(gain * I + N(0, sigma^2)), clamped.
inline cv::Mat darkenImage(const cv::Mat& mono8, double gain, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  cv::Mat out(mono8.size(), CV_8UC1);
  for (int y = 0; y < mono8.rows; ++y)
    for (int x = 0; x < mono8.cols; ++x) {
      const double v = gain * mono8.at<uint8_t>(y, x) + noise(rng);
      out.at<uint8_t>(y, x) = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  return out;
}

}  // namespace lmsckf::test
