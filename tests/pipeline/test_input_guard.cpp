// The input policy (pipeline/input_guard.h): what is dropped, how it is
// counted and named, and that strict mode stops at the first bad item.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/error.h"
#include "pipeline/input_guard.h"

namespace lmsckf::pipeline {
namespace {

ImuSample imu(int64_t t_ns, double gx = 0.0) {
  ImuSample s;
  s.t_ns = t_ns;
  s.gyro_radps.x() = gx;
  return s;
}

TEST(InputGuard, DropsNonFiniteOutOfOrderAndDuplicateImuAndNamesEach) {
  std::vector<std::string> log;
  InputGuard g(false, [&](const std::string& l) { log.push_back(l); });
  EXPECT_TRUE(g.acceptImu(imu(10), "/imu0"));
  EXPECT_FALSE(g.acceptImu(imu(20, NAN), "/imu0"));
  EXPECT_FALSE(g.acceptImu(imu(10), "/imu0"));  // duplicate stamp
  EXPECT_FALSE(g.acceptImu(imu(5), "/imu0"));   // older
  EXPECT_TRUE(g.acceptImu(imu(20), "/imu0"));   // the NaN sample did not move the order forward
  EXPECT_EQ(g.dropped(), 3u);
  EXPECT_EQ(g.dropped(InputFault::kNonFinite), 1u);
  EXPECT_EQ(g.dropped(InputFault::kOutOfOrder), 2u);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0], "dropped non_finite: /imu0 t_ns=20: angular_velocity is not finite");
  EXPECT_EQ(log[1], "dropped out_of_order: /imu0 t_ns=10: timestamp 10 does not increase (previous 10)");
  EXPECT_EQ(g.summary(), "3 (non_finite 1, out_of_order 2)");
  EXPECT_EQ(g.first(), "/imu0 t_ns=20: angular_velocity is not finite");
}

TEST(InputGuard, DropsImagesOfTheWrongTypeOrSize) {
  InputGuard g;
  StereoImages ok;
  ok.t_ns = 7;
  ok.cam0 = cv::Mat(4, 6, CV_8UC1, cv::Scalar(0));
  EXPECT_TRUE(g.acceptStereo(ok, 6, 4, "frame"));
  EXPECT_TRUE(g.acceptStereo(ok, 0, 0, "frame"));  // any size
  StereoImages small = ok;
  small.cam1 = cv::Mat(2, 3, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(g.acceptStereo(small, 6, 4, "frame"));
  StereoImages colour = ok;
  colour.cam0 = cv::Mat(4, 6, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_FALSE(g.acceptStereo(colour, 6, 4, "frame"));
  StereoImages empty = ok;
  empty.cam0 = cv::Mat();
  EXPECT_FALSE(g.acceptStereo(empty, 0, 0, "frame"));
  EXPECT_EQ(g.dropped(InputFault::kWrongFormat), 3u);
  EXPECT_EQ(g.summary(), "3 (wrong_format 3)");
}

TEST(InputGuard, RejectCountsReaderAndConverterErrorsByTheirFault) {
  InputGuard g;
  g.reject(InputError("cam0/data/1.png", "cannot decode image", InputFault::kUndecodable));
  g.reject(InputError("imu0/data.csv", 12, "not a number w_x: 'x'", InputFault::kMalformed));
  g.reject(InputError("/lmsckf/features", "something else"));
  EXPECT_EQ(g.dropped(), 3u);
  EXPECT_EQ(g.summary(), "3 (other 1, malformed 1, undecodable 1)");
  EXPECT_EQ(g.first(), "cam0/data/1.png: cannot decode image");
}

TEST(InputGuard, StrictStopsAtTheFirstBadItemAfterCountingAndLoggingIt) {
  std::vector<std::string> log;
  InputGuard g(true, [&](const std::string& l) { log.push_back(l); });
  EXPECT_TRUE(g.acceptImu(imu(10), "/imu0"));
  try {
    g.acceptImu(imu(10), "/imu0");
    ADD_FAILURE() << "no stop";
  } catch (const StrictStop& e) {
    EXPECT_EQ(e.fault(), InputFault::kOutOfOrder);
    EXPECT_EQ(std::string(e.what()), "/imu0 t_ns=10: timestamp 10 does not increase (previous 10)");
  }
  EXPECT_EQ(g.dropped(), 1u);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].rfind("stopped at out_of_order: /imu0 t_ns=10", 0), 0u) << log[0];
  EXPECT_THROW(g.reject(InputError("x", "y", InputFault::kMalformed)), StrictStop);
}

}  // namespace
}  // namespace lmsckf::pipeline
