#include "track_drawing.h"

#include <opencv2/imgproc.hpp>

namespace lmsckf::track {

cv::Mat TrackDrawer::draw(const StereoImages& images, const FeatureFrame& frame, const std::string& caption) {
  const cv::Mat& l = images.cam0;
  cv::Mat canvas(l.rows, 2 * l.cols, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::cvtColor(l, canvas(cv::Rect(0, 0, l.cols, l.rows)), cv::COLOR_GRAY2BGR);
  if (images.hasCam1())
    cv::cvtColor(images.cam1, canvas(cv::Rect(l.cols, 0, images.cam1.cols, images.cam1.rows)), cv::COLOR_GRAY2BGR);

  std::map<uint64_t, std::vector<cv::Point2f>> next;
  for (const FeatureObservation& f : frame.features) {
    std::vector<cv::Point2f> trail;
    if (auto it = trails_.find(f.id); it != trails_.end()) trail = std::move(it->second);
    trail.emplace_back(float(f.uv0_px.x()), float(f.uv0_px.y()));
    if (int(trail.size()) > trail_length_) trail.erase(trail.begin());
    // Young tracks red, older ones shading to green.
    const double a = std::min(1.0, double(f.age) / 10.0);
    const cv::Scalar colour(0, 255 * a, 255 * (1.0 - a));
    for (size_t k = 1; k < trail.size(); ++k) cv::line(canvas, trail[k - 1], trail[k], colour, 1, cv::LINE_AA);
    cv::circle(canvas, trail.back(), 3, colour, 1, cv::LINE_AA);
    if (f.has_cam1) {
      const cv::Point2f p1(float(f.uv1_px.x()) + float(l.cols), float(f.uv1_px.y()));
      cv::circle(canvas, p1, 3, cv::Scalar(255, 200, 0), 1, cv::LINE_AA);
    }
    next[f.id] = std::move(trail);
  }
  trails_.swap(next);
  cv::putText(canvas, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(canvas, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return canvas;
}

}  // namespace lmsckf::track
