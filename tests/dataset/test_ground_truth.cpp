#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "dataset/ground_truth.h"

namespace lmsckf {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("lmsckf_gt_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(GroundTruth, ReadsTumWithExactNanoseconds) {
  const auto f = writeTemp("a.txt",
                           "# timestamp(s) tx ty tz qx qy qz qw\n"
                           "1403715524.90714 0.5 1.9 0.97 0 0 0 1\n"
                           "1403715524.912140001 0.6 1.9 0.97 0 0 0.7071068 0.7071068\n");
  const GroundTruth gt = loadGroundTruth(f);
  ASSERT_EQ(gt.samples.size(), 2u);
  EXPECT_FALSE(gt.has_velocity_and_biases);
  EXPECT_EQ(gt.samples[0].t_ns, 1403715524907140000LL);
  EXPECT_EQ(gt.samples[1].t_ns, 1403715524912140001LL);
  EXPECT_NEAR(gt.samples[1].q_W_B_hamilton.z(), std::sqrt(0.5), 1e-6);
}

TEST(GroundTruth, WriteTumRoundTrips) {
  std::vector<GroundTruthSample> poses(2);
  poses[0].t_ns = 1000000000LL;
  poses[1].t_ns = 1050000000LL;
  poses[1].p_W_B = {1.25, -2.5, 3.0};
  const auto f = writeTemp("b.txt", "");
  writeTum(f, poses);
  const GroundTruth gt = loadGroundTruth(f);
  ASSERT_EQ(gt.samples.size(), 2u);
  EXPECT_EQ(gt.samples[1].t_ns, 1050000000LL);
  EXPECT_DOUBLE_EQ(gt.samples[1].p_W_B.y(), -2.5);
}

TEST(GroundTruth, RejectsBadRowsWithFileAndLine) {
  const auto f = writeTemp("c.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n1.5 0 0 0 0 0 0 1\n");
  try {
    loadGroundTruth(f);
    FAIL() << "non-monotonic time accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(f + ":3"), std::string::npos) << e.what();
  }
  const auto g = writeTemp("d.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 zero 0 0 0 0 1\n");
  EXPECT_THROW(loadGroundTruth(g), InputError);
  EXPECT_THROW(loadGroundTruth("/nonexistent/gt.csv"), InputError);
}

}  // namespace
}  // namespace lmsckf
