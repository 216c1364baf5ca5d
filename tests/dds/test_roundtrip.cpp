// Two-process DDS round trip: a spawned peer publishes a real EuRoC stereo
// pair and IMU samples; this process receives them and checks them
// byte-exact. Isolation: domain id and topic prefix derived from this
// process' pid, shared-memory-only transport.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <opencv2/core.hpp>

#include "common/test_paths.h"
#include "dds/conversions.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "roundtrip_data.h"

extern char** environ;

namespace lmsckf::dds {
namespace {

using namespace std::chrono_literals;

/// Domain 1..232 from the pid: concurrent ctest processes differ in pid; the
/// topic prefix also carries the pid, so even a domain collision cannot mix
/// two runs' samples.
int testDomain() {
  return 1 + static_cast<int>(getpid() % 232);
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  return rc == 0 ? pid : -1;
}

TEST(DdsRoundTrip, StereoPairAndImuArriveByteExactInAnotherProcess) {
  const size_t kImu = 100;
  const std::string dataset = test::testDataDir() + "/euroc_v101_excerpt";
  const test::RoundTripData expected = test::loadRoundTripData(dataset, kImu);
  const int domain = testDomain();
  const std::string prefix = "/test_" + std::to_string(getpid());

  ParticipantConfig pc;
  pc.domain_id = domain;
  pc.transport = TransportMode::kShmOnly;
  pc.name = "roundtrip_test";
  Participant participant(pc);

  std::mutex m;
  std::condition_variable cv;
  std::vector<sensor_msgs::msg::Image> cam0, cam1;
  std::vector<sensor_msgs::msg::Imu> imu;
  auto store = [&](auto& vec) {
    return [&](const auto& msg, const fdds::SampleInfo&) {
      {
        std::lock_guard<std::mutex> lock(m);
        vec.push_back(msg);
      }
      cv.notify_all();
    };
  };
  Reader<sensor_msgs::msg::Image> r0(participant, rosTopic(prefix + "/cam0/image_raw"), StreamQos::sensor(true, 2),
                                     store(cam0));
  Reader<sensor_msgs::msg::Image> r1(participant, rosTopic(prefix + "/cam1/image_raw"), StreamQos::sensor(true, 2),
                                     store(cam1));
  Reader<sensor_msgs::msg::Imu> ri(participant, rosTopic(prefix + "/imu0"), StreamQos::sensor(true, 400), store(imu));

  const std::string peer = test::binDir() + "/lmsckf_test_dds_peer";
  const pid_t pid = spawn({peer, std::to_string(domain), prefix, dataset, std::to_string(kImu)});
  ASSERT_GT(pid, 0) << "cannot spawn " << peer;

  bool complete = false;
  {
    std::unique_lock<std::mutex> lock(m);
    complete = cv.wait_for(lock, 30s, [&] { return cam0.size() >= 1 && cam1.size() >= 1 && imu.size() >= kImu; });
  }
  if (!complete) kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(complete) << "received cam0 " << cam0.size() << " cam1 " << cam1.size() << " imu " << imu.size();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);

  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(cam0.size(), 1u);
  ASSERT_EQ(cam1.size(), 1u);
  ASSERT_EQ(imu.size(), kImu);
  for (int k = 0; k < 2; ++k) {
    const auto& msg = (k == 0 ? cam0 : cam1).front();
    const cv::Mat& img = (k == 0 ? expected.stereo.cam0 : expected.stereo.cam1);
    ASSERT_TRUE(img.isContinuous());
    EXPECT_EQ(fromTimeMsg(msg.header().stamp()), expected.stereo.t_ns);
    EXPECT_EQ(msg.width(), static_cast<uint32_t>(img.cols));
    EXPECT_EQ(msg.height(), static_cast<uint32_t>(img.rows));
    ASSERT_EQ(msg.data().size(), img.total());
    EXPECT_EQ(std::memcmp(msg.data().data(), img.data, img.total()), 0) << "cam" << k << " bytes differ";
    EXPECT_EQ(cv::norm(fromImageMsg(msg, "cam"), img, cv::NORM_INF), 0.0);
  }
  for (size_t i = 0; i < kImu; ++i) {
    const ImuSample s = fromImuMsg(imu[i], "imu");
    EXPECT_EQ(s.t_ns, expected.imu[i].t_ns) << i;
    EXPECT_EQ(s.gyro_radps, expected.imu[i].gyro_radps) << i;  // exact doubles
    EXPECT_EQ(s.acc_mps2, expected.imu[i].acc_mps2) << i;
  }
  if (!expected.real) std::cout << "note: tests/data/euroc_v101_excerpt absent, used a generated pair\n";
}

}  // namespace
}  // namespace lmsckf::dds
