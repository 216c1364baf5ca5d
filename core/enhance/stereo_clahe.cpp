#include "enhance/stereo_clahe.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

namespace lmsckf::enhance {

void StereoClahe::accumulate(const cv::Mat& img, int tile_w, int tile_h) {
  const int tx_n = p_.tiles_x, ty_n = p_.tiles_y;
  for (int ty = 0; ty < ty_n; ++ty) {
    for (int y = ty * tile_h; y < (ty + 1) * tile_h; ++y) {
      const uint8_t* row = img.ptr<uint8_t>(y);
      int* h_row = hist_.data() + static_cast<size_t>(ty) * tx_n * 256;
      for (int tx = 0; tx < tx_n; ++tx) {
        int* h = h_row + tx * 256;
        const uint8_t* p = row + tx * tile_w;
        for (int x = 0; x < tile_w; ++x) ++h[p[x]];
      }
    }
  }
}

void StereoClahe::apply(const cv::Mat* in, cv::Mat* out, int n, double clip_limit) {
  CV_Assert(n >= 1 && n <= 2);
  const cv::Size size = in[0].size();
  for (int i = 0; i < n; ++i) CV_Assert(in[i].type() == CV_8UC1 && in[i].size() == size);
  const int tx_n = p_.tiles_x, ty_n = p_.tiles_y, tiles = tx_n * ty_n;
  hist_.assign(static_cast<size_t>(tiles) * 256, 0);
  lut_.resize(static_cast<size_t>(tiles) * 256);

  // Histograms, on a reflect-101 padded copy when the grid does not divide the size (as OpenCV).
  int tile_w, tile_h;
  if (size.width % tx_n == 0 && size.height % ty_n == 0) {
    tile_w = size.width / tx_n;
    tile_h = size.height / ty_n;
    for (int i = 0; i < n; ++i) accumulate(in[i], tile_w, tile_h);
  } else {
    cv::Mat ext;
    for (int i = 0; i < n; ++i) {
      cv::copyMakeBorder(in[i], ext, 0, ty_n - size.height % ty_n, 0, tx_n - size.width % tx_n, cv::BORDER_REFLECT_101);
      tile_w = ext.cols / tx_n;
      tile_h = ext.rows / ty_n;
      accumulate(ext, tile_w, tile_h);
    }
  }
  const int tile_total = tile_w * tile_h * n;
  int clip = 0;
  if (clip_limit > 0.0) clip = std::max(static_cast<int>(clip_limit * tile_total / 256), 1);
  const float lut_scale = 255.0f / static_cast<float>(tile_total);
  for (int t = 0; t < tiles; ++t) {
    int* h = hist_.data() + static_cast<size_t>(t) * 256;
    if (clip > 0) {
      int clipped = 0;
      for (int i = 0; i < 256; ++i)
        if (h[i] > clip) clipped += h[i] - clip, h[i] = clip;
      const int batch = clipped / 256;
      int residual = clipped - batch * 256;
      for (int i = 0; i < 256; ++i) h[i] += batch;
      if (residual != 0) {
        const int step = std::max(256 / residual, 1);
        for (int i = 0; i < 256 && residual > 0; i += step, --residual) ++h[i];
      }
    }
    uint8_t* lut = lut_.data() + static_cast<size_t>(t) * 256;
    int sum = 0;
    for (int i = 0; i < 256; ++i) {
      sum += h[i];
      lut[i] = cv::saturate_cast<uint8_t>(static_cast<float>(sum) * lut_scale);
    }
  }

  // Bilinear interpolation between the four nearest tile curves, with
  // 11-bit fixed-point weights (OpenCV uses float; the results differ by at most one grey
  // level on a few pixels, see tests). Columns are walked segment by segment
  // (tile centre to tile centre) so the four curves are fixed in the inner loop.
  const float inv_tw = 1.0f / static_cast<float>(tile_w), inv_th = 1.0f / static_cast<float>(tile_h);
  xa_q_.resize(size.width);
  seg_x_.clear();
  seg_t1_.clear();
  seg_t2_.clear();
  int prev_tx1 = -2;
  for (int x = 0; x < size.width; ++x) {
    const float txf = static_cast<float>(x) * inv_tw - 0.5f;
    int tx1 = cvFloor(txf);
    const float xa = txf - static_cast<float>(tx1);
    xa_q_[x] = static_cast<int>(std::lround(xa * 2048.0f));
    int tx2 = tx1 + 1;
    if (tx1 != prev_tx1) {
      seg_x_.push_back(x);
      seg_t1_.push_back(std::max(tx1, 0) * 256);
      seg_t2_.push_back(std::min(tx2, tx_n - 1) * 256);
      prev_tx1 = tx1;
    }
  }
  seg_x_.push_back(size.width);
  const int n_seg = static_cast<int>(seg_t1_.size());
  for (int i = 0; i < n; ++i) {
    out[i].create(size, CV_8UC1);
    for (int y = 0; y < size.height; ++y) {
      const float tyf = static_cast<float>(y) * inv_th - 0.5f;
      int ty1 = cvFloor(tyf);
      int ty2 = ty1 + 1;
      const int ya = static_cast<int>(std::lround((tyf - static_cast<float>(ty1)) * 2048.0f)), ya1 = 2048 - ya;
      ty1 = std::max(ty1, 0);
      ty2 = std::min(ty2, ty_n - 1);
      const uint8_t* l1 = lut_.data() + static_cast<size_t>(ty1) * tx_n * 256;
      const uint8_t* l2 = lut_.data() + static_cast<size_t>(ty2) * tx_n * 256;
      const uint8_t* src = in[i].ptr<uint8_t>(y);
      uint8_t* dst = out[i].ptr<uint8_t>(y);
      for (int sg = 0; sg < n_seg; ++sg) {
        const uint8_t* a1 = l1 + seg_t1_[sg];
        const uint8_t* b1 = l1 + seg_t2_[sg];
        const uint8_t* a2 = l2 + seg_t1_[sg];
        const uint8_t* b2 = l2 + seg_t2_[sg];
        for (int x = seg_x_[sg]; x < seg_x_[sg + 1]; ++x) {
          const int v = src[x];
          const int left = a1[v] * ya1 + a2[v] * ya;  // 0 .. 255*256
          const int right = b1[v] * ya1 + b2[v] * ya;
          const int res = left * 2048 + (right - left) * xa_q_[x];  // 0 .. 255*2^22 < 2^31
          dst[x] = static_cast<uint8_t>((res + (1 << 21)) >> 22);
        }
      }
    }
  }
}

}  // namespace lmsckf::enhance
