#include <gtest/gtest.h>

#include "common/math.h"
#include "track/stereo_geometry.h"

using namespace lmsckf::track;

TEST(StereoGeometry, EpipolarDistanceAndDepthOfAKnownPoint) {
  const Eigen::Matrix3d R = lmsckf::expSO3(Eigen::Vector3d(0.01, -0.002, 0.003));
  const Eigen::Vector3d t(-0.11, 0.001, 0.0005);
  const Eigen::Vector3d p_C0(0.4, -0.3, 3.0);
  const Eigen::Vector3d p_C1 = R * p_C0 + t;
  const Eigen::Vector2d x0 = p_C0.head<2>() / p_C0.z(), x1 = p_C1.head<2>() / p_C1.z();
  const Eigen::Matrix3d E = essentialMatrix(R, t);
  EXPECT_LT(epipolarDistance(E, x0, x1), 1e-12);
  const auto d = triangulateDepth(R, t, x0, x1);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 3.0, 1e-9);
  // Moving x1 perpendicular to the (near-horizontal) epipolar line by 1e-3 gives ~1e-3.
  EXPECT_NEAR(epipolarDistance(E, x0, x1 + Eigen::Vector2d(0.0, 1e-3)), 1e-3, 5e-5);
}
