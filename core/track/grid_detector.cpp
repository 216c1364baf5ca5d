#include "track/grid_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/features2d.hpp>

namespace lmsckf::track {

namespace {

/// FAST thresholds of the passes over a needy cell before the one at the
/// configured threshold, as multiples of it, strongest first. A cost choice
/// only (the corners taken are the same for any values): chosen by callgrind
/// instruction counts on the demo clip (docs/tracker.md, Speed).
constexpr int kFastPassFactors[] = {8, 4, 2};

/// Buckets of side min_distance: a neighbour closer than min_distance lies in
/// the 3x3 buckets around a point.
class DistanceGrid {
 public:
  DistanceGrid(int width, int height, double min_distance)
      : d2_(min_distance * min_distance),
        side_(std::max(1.0, min_distance)),
        cols_(int(std::ceil(width / side_)) + 1),
        rows_(int(std::ceil(height / side_)) + 1),
        buckets_(size_t(cols_ * rows_)) {}
  bool isFree(const cv::Point2f& p) const {
    if (d2_ <= 0.0) return true;
    const int bc = bucketCol(p), br = bucketRow(p);
    for (int r = std::max(0, br - 1); r <= std::min(rows_ - 1, br + 1); ++r)
      for (int c = std::max(0, bc - 1); c <= std::min(cols_ - 1, bc + 1); ++c)
        for (const cv::Point2f& q : buckets_[index(r, c)]) {
          const double dx = p.x - q.x, dy = p.y - q.y;
          if (dx * dx + dy * dy < d2_) return false;
        }
    return true;
  }
  void add(const cv::Point2f& p) { buckets_[index(bucketRow(p), bucketCol(p))].push_back(p); }

 private:
  size_t index(int r, int c) const {
    return static_cast<size_t>(r) * static_cast<size_t>(cols_) + static_cast<size_t>(c);
  }
  int bucketCol(const cv::Point2f& p) const { return std::min(cols_ - 1, std::max(0, int(p.x / side_))); }
  int bucketRow(const cv::Point2f& p) const { return std::min(rows_ - 1, std::max(0, int(p.y / side_))); }
  double d2_, side_;
  int cols_, rows_;
  std::vector<std::vector<cv::Point2f>> buckets_;
};

}  // namespace

std::vector<cv::Point2f> detectInGrid(const cv::Mat& image, const std::vector<cv::Point2f>& existing,
                                      const TrackerConfig& cfg, int* candidates,
                                      const std::vector<cv::Point2f>& blocked, int retry_threshold) {
  const GridLayout grid(image.cols, image.rows, cfg.grid_rows, cfg.grid_cols);
  std::vector<int> count(size_t(grid.cells()), 0);
  DistanceGrid dist(image.cols, image.rows, cfg.min_distance_px);
  for (const cv::Point2f& p : existing) {
    ++count[size_t(grid.cellOf(p))];
    dist.add(p);
  }
  for (const cv::Point2f& p : blocked) dist.add(p);
  int total = int(existing.size());
  int inspected = 0;
  std::vector<cv::Point2f> out;
  const int b = cfg.detect_border_px;
  std::vector<cv::KeyPoint> kps;
  // The strongest corners first: FAST at a higher threshold finds exactly the
  // corners whose score reaches it, with the same scores and the same
  // non-maximum suppression among them (a weaker neighbour never suppresses a
  // stronger corner), at a fraction of the cost; most of a textured cell's
  // corners are weak. Only a cell that the strong corners cannot fill is
  // searched again at the next lower threshold, for the corners below the
  // last one. With the stable sort the corners are taken in the same order
  // as by one pass at the configured threshold.
  std::vector<int> thresholds;
  for (const int f : kFastPassFactors) {
    const int t = std::min(254, f * cfg.fast_threshold);
    if (t > cfg.fast_threshold && (thresholds.empty() || t < thresholds.back())) thresholds.push_back(t);
  }
  thresholds.push_back(cfg.fast_threshold);
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const int cell = r * grid.cols + c;
      const auto full = [&] { return count[size_t(cell)] >= cfg.grid_max_per_cell || total >= cfg.max_features; };
      if (count[size_t(cell)] >= cfg.grid_min_per_cell || total >= cfg.max_features) continue;
      // Cell rectangle clipped to the detection border; FAST needs a 3 px ring,
      // so the ROI handed to it is widened by 3 px where the image allows.
      const int x0 = std::max(b, int(std::lround(c * grid.cell_w)));
      const int x1 = std::min(image.cols - b, int(std::lround((c + 1) * grid.cell_w)));
      const int y0 = std::max(b, int(std::lround(r * grid.cell_h)));
      const int y1 = std::min(image.rows - b, int(std::lround((r + 1) * grid.cell_h)));
      if (x1 - x0 < 1 || y1 - y0 < 1) continue;
      const cv::Rect roi(x0 - 3, y0 - 3, x1 - x0 + 6, y1 - y0 + 6);
      // Takes the corners found at `threshold` whose score is below `below`
      // (those above were taken or refused by the pass before).
      const auto take = [&](int threshold, float below) {
        kps.clear();
        cv::FAST(image(roi), kps, threshold, true);
        inspected += int(kps.size());
        // Stable: equal responses (FAST scores are integers) keep FAST's raster order.
        std::stable_sort(kps.begin(), kps.end(),
                         [](const cv::KeyPoint& a, const cv::KeyPoint& b2) { return a.response > b2.response; });
        for (const cv::KeyPoint& k : kps) {
          if (full()) break;
          if (!(k.response < below)) continue;
          const cv::Point2f p(k.pt.x + float(roi.x), k.pt.y + float(roi.y));
          if (p.x < x0 || p.x >= x1 || p.y < y0 || p.y >= y1) continue;  // belongs to a neighbour cell
          if (!dist.isFree(p)) continue;
          dist.add(p);
          out.push_back(p);
          ++count[size_t(cell)];
          ++total;
        }
      };
      // A corner found at threshold t scores at least t (cv::FAST's score).
      float below = std::numeric_limits<float>::infinity();
      for (size_t k = 0; k < thresholds.size() && !full(); ++k) {
        take(thresholds[k], below);
        below = float(thresholds[k]);
      }
      if (retry_threshold > 0 && retry_threshold < cfg.fast_threshold && count[size_t(cell)] < cfg.grid_min_per_cell &&
          !full())
        take(retry_threshold, below);
    }
  }
  if (candidates) *candidates = inspected;
  return out;
}

}  // namespace lmsckf::track
