#pragma once
// Mip-mapped grey textures with mirrored repeat (seamless tiling of photos)
// and trilinear sampling chosen by the pixel footprint, so that distant or
// grazing surfaces are low-pass filtered instead of aliasing (shimmering).
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace lmsckf::synth {

/// One grey texture and its mip levels; immutable after construction (const calls thread-safe).
class MipTexture {
 public:
  static constexpr int kSize = 512;  ///< level-0 size (square, power of two)
  /// From any grey or colour image: centre square crop, resized to kSize, then low-passed by a
  /// Gaussian of `smoothing_texels` (sigma in level-0 texels, mirrored borders as the tiling; 0 = none).
  explicit MipTexture(const cv::Mat& image, std::string name = "", double smoothing_texels = 0.0);
  /// Trilinear sample at texture coordinates (u, v) (1 = one texture width),
  /// with `footprint_texels` = pixel footprint measured in level-0 texels.
  /// Returns reflectance in [0, 1].
  float sample(double u, double v, double footprint_texels) const;
  const std::string& name() const { return name_; }
  float mean() const { return mean_; }  ///< mean reflectance of level 0, [0, 1]

 private:
  float bilinear(int level, double x, double y) const;
  std::vector<cv::Mat> levels_;  // CV_8UC1, kSize >> l
  std::string name_;
  float mean_ = 0.5f;
};

/// Image files of a texture spec: entries separated by ':', each a folder (its
/// *.png / *.jpg / *.jpeg, sorted by name) or an image file; missing entries
/// give nothing.
std::vector<std::string> textureFiles(const std::string& spec);

/// The textures of a scene: the images of `spec` (textureFiles), or
/// procedural ones (noise, tiles, blobs) when it is empty, missing or holds
/// no image, so that the generator never fails for lack of textures.
class TextureBank {
 public:
  /// The readable images of `spec` (others, and images smaller than 16x16, are skipped), each low-passed by
  /// `smoothing_texels` (MipTexture); procedural(seed) when none remains (never smoothed).
  static TextureBank load(const std::string& spec, uint64_t seed, double smoothing_texels = 0.0);
  /// `count` generated textures, deterministic per `seed`.
  static TextureBank procedural(uint64_t seed, int count = 8);
  size_t size() const { return textures_.size(); }
  const MipTexture& operator[](size_t i) const { return textures_[i]; }
  bool isProcedural() const { return procedural_; }  ///< generated, not loaded

 private:
  std::vector<MipTexture> textures_;
  bool procedural_ = false;
};

}  // namespace lmsckf::synth
