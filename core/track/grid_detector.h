#pragma once
// FAST corners with grid bucketing: the image is split into cells; only cells
// holding fewer than grid_min_per_cell live tracks are searched, each is
// filled up to grid_max_per_cell with its strongest corners, and every new
// corner keeps min_distance_px to live tracks and to the other new corners
// (S-MSCKF image_processor's addNewFeatures, with per-cell FAST instead of a
// full-image detection to save time).
#include <opencv2/core.hpp>
#include <vector>

#include "track/tracker_config.h"

namespace lmsckf::track {

/// The detection grid over an image: rows x cols cells of cell_w x cell_h px.
struct GridLayout {
  int rows = 1, cols = 1;
  double cell_w = 1.0, cell_h = 1.0;
  GridLayout() = default;
  GridLayout(int width, int height, int rows_, int cols_)
      : rows(rows_), cols(cols_), cell_w(double(width) / cols_), cell_h(double(height) / rows_) {}
  int cellOf(const cv::Point2f& p) const {
    const int c = std::min(cols - 1, std::max(0, int(p.x / cell_w)));
    const int r = std::min(rows - 1, std::max(0, int(p.y / cell_h)));
    return r * cols + c;
  }
  int cells() const { return rows * cols; }
};

/// Returns the new corners (strongest first within each cell; equal FAST
/// scores in raster order). `candidates` (optional) receives the number of
/// FAST corners inspected in needy cells, summed over the passes (a cell is
/// searched at decreasing thresholds until it is full; the corners taken are
/// those of a single search at config.fast_threshold).
/// `blocked` are positions where recent candidates failed (no stereo match):
/// they keep min_distance_px like live tracks, so the same corner is not
/// detected and rejected again every frame.
/// `retry_threshold` (0 = none; below config.fast_threshold): a cell still holding fewer than
/// grid_min_per_cell corners after that is searched once more at it (TrackerConfig::fast_retry_noise_factor).
std::vector<cv::Point2f> detectInGrid(const cv::Mat& image, const std::vector<cv::Point2f>& existing,
                                      const TrackerConfig& config, int* candidates = nullptr,
                                      const std::vector<cv::Point2f>& blocked = {}, int retry_threshold = 0);

}  // namespace lmsckf::track
