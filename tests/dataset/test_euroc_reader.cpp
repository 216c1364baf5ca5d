// The EuRoC reader on the real V1_01 excerpt bundled in tests/data, and on the
// larger real excerpt in ../shared/data when it is there.
#include <gtest/gtest.h>

#include "common/test_paths.h"
#include "dataset/euroc_dataset.h"

namespace lmsckf {
namespace {

std::string excerpt() {
  return test::testDataDir() + "/euroc_v101_excerpt";
}

TEST(EurocReader, IndexesTheRealExcerpt) {
  const EurocDataset d = EurocDataset::open(excerpt());
  EXPECT_EQ(d.cam0().size(), 6u);
  ASSERT_EQ(d.cam1().size(), 7u);
  EXPECT_FALSE(d.cam1().back().exists);  // listed in data.csv, no PNG on disk
  ASSERT_FALSE(d.warnings().empty());
  EXPECT_NE(d.warnings()[0].find("1403715273562142976.png"), std::string::npos);
  EXPECT_EQ(d.cam0().front().t_ns, 1403715273262142976LL);
  EXPECT_DOUBLE_EQ(d.calibration().cam0.model.fu(), 458.654);
  EXPECT_DOUBLE_EQ(d.calibration().cam1.model.cu(), 379.999);
  EXPECT_NEAR(d.calibration().cam0.T_B_C.translation().x(), -0.0216401454975, 1e-12);
  EXPECT_TRUE(d.hasGroundTruth());
  const GroundTruth gt = d.loadGroundTruth();
  ASSERT_TRUE(gt.has_velocity_and_biases);
  EXPECT_EQ(gt.samples.size(), 60u);
  EXPECT_NEAR(gt.samples[0].gyro_bias_radps.z(), 0.0770299, 1e-9);
}

TEST(EurocReader, PairsStereoRows) {
  const EurocDataset d = EurocDataset::open(excerpt() + "/mav0");  // mav0 itself works too
  const auto pairs = d.stereoPairs();
  ASSERT_EQ(pairs.size(), 6u);
  for (const auto& p : pairs) {
    ASSERT_TRUE(p.cam1.has_value());
    EXPECT_EQ(p.cam1->t_ns, p.t_ns);
    EXPECT_TRUE(p.cam1->exists);
  }
}

TEST(EurocReader, PlayerMergesImuAndFramesInTimestampOrder) {
  const EurocDataset d = EurocDataset::open(excerpt());
  EurocPlayer player(d);
  EurocPlayer::Event e;
  int64_t last = INT64_MIN;
  int imu = 0, frames = 0;
  while (player.next(e)) {
    const int64_t t = e.kind == EurocPlayer::Event::Kind::kImu ? e.imu.t_ns : e.stereo.t_ns;
    EXPECT_GE(t, last);
    if (e.kind == EurocPlayer::Event::Kind::kStereo) {
      ++frames;
      // The IMU sample with the frame's stamp has already been delivered.
      EXPECT_EQ(last, t);
      ASSERT_EQ(e.stereo.cam0.type(), CV_8UC1);
      EXPECT_EQ(e.stereo.cam0.cols, 752);
      EXPECT_TRUE(e.stereo.hasCam1());
    } else {
      ++imu;
    }
    last = t;
  }
  EXPECT_EQ(imu, 600);
  EXPECT_EQ(frames, 6);
}

TEST(EurocReader, ImuValuesAreTheRealOnes) {
  ImuCsvReader r(excerpt() + "/mav0/imu0/data.csv");
  ImuSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(s.t_ns, 1403715273262142976LL);
  EXPECT_NEAR(s.gyro_radps.y(), 0.017453292519943295, 1e-15);
  EXPECT_NEAR(s.acc_mps2.x(), 9.0874956666666655, 1e-12);
}

TEST(EurocReader, PlayerWindowSkipsOutsideSamples) {
  const EurocDataset d = EurocDataset::open(excerpt());
  EurocPlayer::Options o;
  o.start_ns = d.cam0()[2].t_ns;
  o.end_ns = d.cam0()[4].t_ns;
  o.load_images = false;
  EurocPlayer player(d, o);
  EurocPlayer::Event e;
  int frames = 0, imu = 0;
  while (player.next(e)) (e.kind == EurocPlayer::Event::Kind::kStereo ? frames : imu)++;
  EXPECT_EQ(frames, 3);
  EXPECT_EQ(imu, 21);  // 0.1 s at 200 Hz, both ends included
}

TEST(EurocReader, RealMicroSequenceWithFourMissingRightImages) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const EurocDataset d = EurocDataset::open(shared + "/euroc_v101_micro");
  EXPECT_EQ(d.cam0().size(), 95u);
  EXPECT_EQ(d.cam1().size(), 99u);
  size_t missing = 0;
  for (const auto& e : d.cam1()) missing += e.exists ? 0 : 1;
  EXPECT_EQ(missing, 4u);
  size_t imu = 0;
  ImuCsvReader r = d.openImu();
  ImuSample s;
  while (r.next(s)) ++imu;
  EXPECT_EQ(imu, 29120u);
}

}  // namespace
}  // namespace lmsckf
