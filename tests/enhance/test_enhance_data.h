#pragma once
// Real frames for the enhancement tests: the bundled EuRoC V1_01 excerpt
// (tests/data/euroc_v101_excerpt, always present) and helpers.
#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "common/test_paths.h"
#include "enhance/darkening.h"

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

/// The synthetic low light of docs/enhance.md: round(gain * I + N(0, sigma^2)), clamped
/// (enhance::darkenImage with read noise only, noise from std::mt19937(seed)).
inline cv::Mat darkenImage(const cv::Mat& mono8, double gain, double sigma, unsigned seed) {
  enhance::DarkeningModel m;
  m.gain = gain;
  m.read_sigma = sigma;
  return enhance::darkenImage(mono8, m, seed);
}

}  // namespace lmsckf::test
