// Grid detection (grid_detector.h): the corners taken per cell are the
// strongest FAST corners at the configured threshold, strongest first and ties
// in raster order, whatever passes at higher thresholds the detector makes;
// a cell still short of corners is searched again at the retry threshold.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "synthetic_rig.h"
#include "track/grid_detector.h"

using namespace lmsckf::track;

namespace {

/// One FAST search per needy cell at cfg.fast_threshold, corners by score
/// (stable), min distance by brute force: the definition the detector keeps.
std::vector<cv::Point2f> reference(const cv::Mat& img, const std::vector<cv::Point2f>& existing,
                                   const TrackerConfig& cfg, const std::vector<cv::Point2f>& blocked) {
  const GridLayout grid(img.cols, img.rows, cfg.grid_rows, cfg.grid_cols);
  std::vector<int> count(size_t(grid.cells()), 0);
  std::vector<cv::Point2f> taken = existing, out;
  taken.insert(taken.end(), blocked.begin(), blocked.end());
  for (const cv::Point2f& p : existing) ++count[size_t(grid.cellOf(p))];
  int total = int(existing.size());
  const int b = cfg.detect_border_px;
  for (int cell = 0; cell < grid.cells(); ++cell) {
    const int r = cell / grid.cols, c = cell % grid.cols;
    if (count[size_t(cell)] >= cfg.grid_min_per_cell || total >= cfg.max_features) continue;
    const int x0 = std::max(b, int(std::lround(c * grid.cell_w))), y0 = std::max(b, int(std::lround(r * grid.cell_h)));
    const int x1 = std::min(img.cols - b, int(std::lround((c + 1) * grid.cell_w)));
    const int y1 = std::min(img.rows - b, int(std::lround((r + 1) * grid.cell_h)));
    const cv::Rect roi(x0 - 3, y0 - 3, x1 - x0 + 6, y1 - y0 + 6);
    std::vector<cv::KeyPoint> kps;
    cv::FAST(img(roi), kps, cfg.fast_threshold, true);
    std::stable_sort(kps.begin(), kps.end(), [](const auto& a, const auto& k) { return a.response > k.response; });
    for (const cv::KeyPoint& k : kps) {
      if (count[size_t(cell)] >= cfg.grid_max_per_cell || total >= cfg.max_features) break;
      const cv::Point2f p(k.pt.x + float(roi.x), k.pt.y + float(roi.y));
      const bool free = std::none_of(taken.begin(), taken.end(), [&](const cv::Point2f& q) {
        return double(p.x - q.x) * (p.x - q.x) + double(p.y - q.y) * (p.y - q.y) <
               cfg.min_distance_px * cfg.min_distance_px;
      });
      if (!free) continue;
      taken.push_back(p);
      out.push_back(p);
      ++count[size_t(cell)];
      ++total;
    }
  }
  return out;
}

}  // namespace

TEST(GridDetector, TakesTheCornersOfOneSearchAtTheConfiguredThreshold) {
  // Texture whose contrast falls from left to right, plus noise: strong cells
  // are filled by the first passes, weak ones need the configured threshold.
  cv::Mat img = lmsckf::test::proceduralTexture(752, 480, 5);
  img.convertTo(img, CV_32F);
  for (int u = 0; u < img.cols; ++u) img.col(u) = (img.col(u) - 128.0f) * (1.0f - 0.9f * float(u) / img.cols) + 128.0f;
  cv::Mat noise(img.size(), CV_32F);
  cv::randn(noise, 0.0, 2.0);
  img += noise;
  img.convertTo(img, CV_8U);

  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 751.f), v(0.f, 479.f);
  std::vector<cv::Point2f> existing, blocked;
  // y first, then x (gcc's order of the former emplace_back(u(rng), v(rng)): see synth::drawVector2).
  const auto draw = [&] {
    const float y = v(rng);
    return cv::Point2f(u(rng), y);
  };
  for (int i = 0; i < 40; ++i) existing.push_back(draw());
  for (int i = 0; i < 20; ++i) blocked.push_back(draw());

  for (const int threshold : {5, 10, 20, 40}) {
    TrackerConfig cfg;
    cfg.fast_threshold = threshold;
    int candidates = 0;
    const std::vector<cv::Point2f> got = detectInGrid(img, existing, cfg, &candidates, blocked);
    const std::vector<cv::Point2f> want = reference(img, existing, cfg, blocked);
    ASSERT_EQ(got.size(), want.size()) << "threshold " << threshold;
    for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], want[i]) << "threshold " << threshold << ", corner " << i;
    EXPECT_GT(candidates, 0);
  }
  TrackerConfig cfg;
  EXPECT_GT(detectInGrid(img, existing, cfg, nullptr, blocked).size(), 60u);  // the test is not vacuous
}

TEST(GridDetector, RetriesOnlyTheCellsThatStayShortAtALowerThreshold) {
  // Left half: full contrast; right half: a low-contrast copy whose corners score below 10 but above 4.
  cv::Mat img = lmsckf::test::proceduralTexture(752, 480, 5);
  img.convertTo(img, CV_32F);
  img.colRange(376, 752) = (img.colRange(376, 752) - 128.0f) * 0.06f + 128.0f;
  img.convertTo(img, CV_8U);
  TrackerConfig cfg;  // fast_threshold 10, grid 4 x 5, min 6 per cell
  const GridLayout grid(img.cols, img.rows, cfg.grid_rows, cfg.grid_cols);
  auto perCell = [&](const std::vector<cv::Point2f>& pts) {
    std::vector<int> n(size_t(grid.cells()), 0);
    for (const cv::Point2f& p : pts) ++n[size_t(grid.cellOf(p))];
    return n;
  };
  const std::vector<cv::Point2f> once = detectInGrid(img, {}, cfg);
  const std::vector<cv::Point2f> retried = detectInGrid(img, {}, cfg, nullptr, {}, 4);
  const std::vector<int> a = perCell(once), b = perCell(retried);
  int right_once = 0, right_retried = 0;
  for (int cell = 0; cell < grid.cells(); ++cell) {
    const int col = cell % grid.cols;
    if (col <= 1) {  // cells wholly in the full-contrast half: full at 10, never retried
      EXPECT_GE(a[size_t(cell)], cfg.grid_min_per_cell) << "cell " << cell;
      EXPECT_EQ(a[size_t(cell)], b[size_t(cell)]) << "cell " << cell;
    } else if (col >= 3) {  // wholly low-contrast
      right_once += a[size_t(cell)];
      right_retried += b[size_t(cell)];
      EXPECT_GE(b[size_t(cell)], a[size_t(cell)]) << "cell " << cell;
    }
  }
  std::printf("low-contrast cells: %d corners at threshold 10, %d with the retry at 4\n", right_once, right_retried);
  EXPECT_LT(right_once, 2 * 8);                         // at 10 the low-contrast cells are (nearly) empty
  EXPECT_GE(right_retried, cfg.grid_min_per_cell * 8);  // the retry fills them
  // The first corners are those of the single search: the retry only appends.
  for (size_t i = 0, j = 0; i < once.size(); ++i) {
    while (j < retried.size() && !(retried[j] == once[i])) ++j;
    EXPECT_LT(j, retried.size()) << "corner " << i << " of the plain search is missing after the retry";
  }
}
