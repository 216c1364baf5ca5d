// Scene textures: the optional low-pass of the photographs (texture_smoothing_texels), which makes a
// smooth-surface variant of a family (few corners, the held-out photographs' weakness) from the same files.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/config.h"
#include "common/error.h"
#include "synth/synth_config.h"
#include "synth/texture.h"

namespace {

using namespace lmsckf;
using namespace lmsckf::synth;

struct TexelStats {
  double mean = 0.0;      ///< mean reflectance of level 0
  double gradient = 0.0;  ///< mean |difference| of horizontally neighbouring texels
};

TexelStats stats(const MipTexture& t) {
  constexpr int n = MipTexture::kSize;
  TexelStats s;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      // Texel centres at footprint 0: level 0 exactly.
      const float a = t.sample((x + 0.5) / n, (y + 0.5) / n, 0.0);
      const float b = t.sample((x + 1.5) / n, (y + 0.5) / n, 0.0);
      s.mean += a;
      s.gradient += std::abs(b - a);
    }
  s.mean /= double(n) * n;
  s.gradient /= double(n) * n;
  return s;
}

TEST(SynthTexture, SmoothingLowPassesThePhotographsAndKeepsTheirMean) {
  const TextureBank raw = TextureBank::load(defaultTexturesDir(), 1);
  const TextureBank smooth = TextureBank::load(defaultTexturesDir(), 1, 6.0);
  ASSERT_FALSE(raw.isProcedural());
  ASSERT_EQ(raw.size(), smooth.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    ASSERT_EQ(raw[i].name(), smooth[i].name());
    const TexelStats a = stats(raw[i]), b = stats(smooth[i]);
    EXPECT_NEAR(b.mean, a.mean, 0.01) << raw[i].name();
    // A Gaussian of sigma 6 texels keeps < 40 % of the texel-to-texel differences of every photograph (34 % of
    // the already smooth stuff.jpg, less of the others).
    EXPECT_LT(b.gradient, 0.4 * a.gradient) << raw[i].name() << ": " << a.gradient << " -> " << b.gradient;
    EXPECT_GT(b.gradient, 0.0) << raw[i].name();
  }
}

TEST(SynthTexture, SmoothingKeyIsReadAndRangeChecked) {
  EXPECT_DOUBLE_EQ(SynthConfig::fromYaml(ConfigNode::parse("texture_smoothing_texels: 4\n")).texture_smoothing_texels,
                   4.0);
  EXPECT_DOUBLE_EQ(SynthConfig::fromYaml(ConfigNode::parse("seed: 3\n")).texture_smoothing_texels, 0.0);
  try {
    SynthConfig::fromYaml(ConfigNode::parse("texture_smoothing_texels: -1\n"));
    FAIL() << "a negative smoothing was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("texture_smoothing_texels"), std::string::npos) << e.what();
  }
}

}  // namespace
