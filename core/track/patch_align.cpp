#include "track/patch_align.h"

#include <algorithm>
#include <cmath>

#include "track/patch_ncc.h"

namespace lmsckf::track {
namespace {

/// Normalises n values in place to zero mean, unit variance. False if flat.
bool normalise(float* v, int n, double min_variance) {
  double s = 0, ss = 0;
  for (int i = 0; i < n; ++i) s += v[i], ss += double(v[i]) * v[i];
  const double mean = s / n, var = ss / n - mean * mean;
  if (!(var >= min_variance)) return false;
  const float inv_sd = float(1.0 / std::sqrt(var)), m = float(mean);
  for (int i = 0; i < n; ++i) v[i] = (v[i] - m) * inv_sd;
  return true;
}

}  // namespace

bool makeAlignTemplate(const cv::Mat& img, const cv::Point2f& p, int r, AlignTemplate& out, double min_variance,
                       double min_eig) {
  const size_t side = 2 * size_t(r) + 1, big = side + 2, n = side * side;
  std::vector<float> ext(big * big);
  if (!samplePatch(img, p, r + 1, ext.data())) return false;
  // Statistics of the inner patch; the extended one (1 px more for the
  // central differences) is normalised with them, so the gradients are
  // those of the normalised template.
  double s = 0, ss = 0;
  for (size_t y = 1; y <= side; ++y)
    for (size_t x = 1; x <= side; ++x) {
      const double v = ext[y * big + x];
      s += v, ss += v * v;
    }
  const double mean = s / double(n), var = ss / double(n) - mean * mean;
  if (!(var >= min_variance)) return false;
  const float inv_sd = float(1.0 / std::sqrt(var)), m = float(mean);
  for (float& v : ext) v = (v - m) * inv_sd;
  out.r = r;
  out.values.resize(n);
  out.gx.resize(n);
  out.gy.resize(n);
  double hxx = 0, hxy = 0, hyy = 0;
  for (size_t y = 0; y < side; ++y) {
    for (size_t x = 0; x < side; ++x) {
      const size_t c = (y + 1) * big + x + 1, k = y * side + x;
      out.values[k] = ext[c];
      const float gx = 0.5f * (ext[c + 1] - ext[c - 1]), gy = 0.5f * (ext[c + big] - ext[c - big]);
      out.gx[k] = gx;
      out.gy[k] = gy;
      hxx += double(gx) * gx, hxy += double(gx) * gy, hyy += double(gy) * gy;
    }
  }
  // Smaller eigenvalue of [hxx hxy; hxy hyy] per pixel.
  const double tr = hxx + hyy, det = hxx * hyy - hxy * hxy;
  const double lmin = 0.5 * (tr - std::sqrt(std::max(0.0, tr * tr - 4.0 * det)));
  if (!(lmin / double(n) >= min_eig) || !(det > 0.0)) return false;
  out.h_inv[0] = hyy / det;
  out.h_inv[1] = -hxy / det;
  out.h_inv[2] = hxx / det;
  return true;
}

AlignResult alignToTemplate(const cv::Mat& img, const AlignTemplate& tpl, const cv::Point2f& start, int max_iterations,
                            double eps_px, double max_shift_px, std::vector<float>* scratch) {
  AlignResult res;
  res.p = start;
  const int side = 2 * tpl.r + 1, n = side * side;
  if (int(tpl.values.size()) != n) return res;
  std::vector<float> local;
  std::vector<float>& cur = scratch ? *scratch : local;
  cur.resize(static_cast<size_t>(n));
  cv::Point2f p = start;
  for (int it = 0; it < max_iterations; ++it) {
    res.iterations = it + 1;
    if (!samplePatch(img, p, tpl.r, cur.data()) || !normalise(cur.data(), n, 1e-6)) return res;
    double bx = 0, by = 0;
    for (int k = 0; k < n; ++k) {
      const double e = double(cur[size_t(k)]) - tpl.values[size_t(k)];
      bx += tpl.gx[size_t(k)] * e, by += tpl.gy[size_t(k)] * e;
    }
    // Inverse compositional: the template moved by (dx, dy), so the image
    // position moves by the opposite.
    const double dx = tpl.h_inv[0] * bx + tpl.h_inv[1] * by, dy = tpl.h_inv[1] * bx + tpl.h_inv[2] * by;
    p.x -= float(dx);
    p.y -= float(dy);
    if (!(std::hypot(p.x - start.x, p.y - start.y) <= max_shift_px)) return res;
    if (std::hypot(dx, dy) < eps_px) {
      res.converged = true;
      res.p = p;
      return res;
    }
  }
  return res;
}

}  // namespace lmsckf::track
