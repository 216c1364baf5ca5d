// The legacy sensor model (the default) must keep producing today's frames bit
// for bit: many tests elsewhere pin numbers on clips made with it.
#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/core.hpp>

#include "synth/generator.h"

namespace lmsckf::synth {
namespace {

uint64_t fnv1a(const cv::Mat& img) {
  uint64_t h = 1469598103934665603ULL;
  for (int v = 0; v < img.rows; ++v) {
    const uint8_t* p = img.ptr<uint8_t>(v);
    for (int u = 0; u < img.cols; ++u) h = (h ^ p[u]) * 1099511628211ULL;
  }
  return h;
}

TEST(SynthLegacyOutput, DefaultModelRendersTodaysFrames) {
  SynthConfig c;
  c.builtin = "figure8";
  c.duration_s = 3.0;
  c.difficulty = "difficult";
  c.bright_lead_s = 0.5;
  c.seed = 5;
  c.blur = true;
  const SyntheticWorld world(c);
  // A bright frame and one inside the first dark episode (blurred, long exposure).
  const StereoImages bright = world.renderStereo(2);
  const StereoImages dark = world.renderStereo(30);
  EXPECT_DOUBLE_EQ(world.illumination(2), 0.8);
  EXPECT_NEAR(world.illumination(30), 0.057132310, 1e-9);
  EXPECT_DOUBLE_EQ(world.exposureMs(30), 20.0);
  // FNV-1a of the pixels, recorded from the generator before the EMVA model existed.
  EXPECT_EQ(fnv1a(bright.cam0), 0x0ea7ece79a497f0dULL);
  EXPECT_EQ(fnv1a(bright.cam1), 0x8ce41e91cae62e29ULL);
  EXPECT_EQ(fnv1a(dark.cam0), 0xf06f314362ab8f5aULL);
  EXPECT_EQ(fnv1a(dark.cam1), 0x3948c9c568c9047fULL);
}

}  // namespace
}  // namespace lmsckf::synth
