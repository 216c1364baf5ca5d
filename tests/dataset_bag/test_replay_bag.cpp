// lmsckf_replay publishes a ROS 1 bag exactly as it publishes the folder the
// bag was written from: the real binary runs twice (folder, then bag) on this
// test's own domain id over shared memory, and a subscriber in this process
// compares what arrives (count, stamps, image bytes, IMU values). The replay
// runs lossless and waits (--wait-for) until this process reports "ready"
// (its readers and its frame_ack writer matched); this process acknowledges
// every cam0 image it received, so nothing is lost to discovery or to a
// loaded machine, and no sleeps are needed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "common/run_tool.h"
#include "common/spawn_logged.h"
#include "common/test_paths.h"
#include "dataset_bag/rosbag_source.h"
#include "dds/component.h"
#include "dds/conversions.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/topics.h"

namespace lmsckf::dds {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kReplay = test::binDir() + "/lmsckf_replay";

std::string excerpt() {
  return test::testDataDir() + "/euroc_v101_excerpt";
}
int domainId() {
  return 1 + (getpid() * 7 + 101) % 232;
}

/// This test's own topic names (a test on a colliding domain id cannot cross-talk).
std::string ownTopic(const std::string& ros_name) {
  return "/bagtest" + std::to_string(getpid()) + ros_name;
}

struct Received {
  std::vector<int64_t> cam0_ns, cam1_ns;
  std::vector<std::string> cam0, cam1;  ///< "WxH:" + pixels
  std::vector<ImuSample> imu;
};

std::string bytesOf(const sensor_msgs::msg::Image& m) {
  EXPECT_EQ(m.encoding(), "mono8");
  return std::to_string(m.width()) + "x" + std::to_string(m.height()) + ":" +
         std::string(reinterpret_cast<const char*>(m.data().data()), m.data().size());
}

/// One replay run of `dataset` received by this process.
Received replayAndReceive(const std::string& dataset, const std::string& log) {
  ParticipantConfig pc;
  pc.domain_id = domainId();
  pc.name = "test_replay_bag";
  pc.transport = TransportMode::kShmOnly;
  Participant participant(pc);
  std::mutex m;
  std::condition_variable cv;
  Received got;
  bool done = false;
  Reader<sensor_msgs::msg::Image> r0(participant, rosTopic(ownTopic(topic::kCam0Raw)), StreamQos::sensor(true, 100),
                                     [&](const sensor_msgs::msg::Image& msg, const fdds::SampleInfo&) {
                                       {
                                         std::lock_guard<std::mutex> lock(m);
                                         got.cam0_ns.push_back(fromTimeMsg(msg.header().stamp()));
                                         got.cam0.push_back(bytesOf(msg));
                                       }
                                       cv.notify_all();
                                     });
  Reader<sensor_msgs::msg::Image> r1(participant, rosTopic(ownTopic(topic::kCam1Raw)), StreamQos::sensor(true, 100),
                                     [&](const sensor_msgs::msg::Image& msg, const fdds::SampleInfo&) {
                                       std::lock_guard<std::mutex> lock(m);
                                       got.cam1_ns.push_back(fromTimeMsg(msg.header().stamp()));
                                       got.cam1.push_back(bytesOf(msg));
                                     });
  Reader<sensor_msgs::msg::Imu> ri(participant, rosTopic(ownTopic(topic::kImu)), StreamQos::sensor(true, 1000),
                                   [&](const sensor_msgs::msg::Imu& msg, const fdds::SampleInfo&) {
                                     std::lock_guard<std::mutex> lock(m);
                                     got.imu.push_back(fromImuMsg(msg, "imu0"));
                                   });
  Writer<lmsckf_msgs::msg::FrameAck> acks(participant, rosTopic(ownTopic(topic::kFrameAck)),
                                          StreamQos::sensor(true, 50));
  // Acknowledges each received cam0 image (the backend's role in lossless mode).
  std::thread acker([&] {
    size_t acked = 0;
    std::unique_lock<std::mutex> lock(m);
    for (;;) {
      cv.wait(lock, [&] { return done || got.cam0_ns.size() > acked; });
      if (got.cam0_ns.size() == acked) return;  // done
      lmsckf_msgs::msg::FrameAck ack;
      std_msgs::msg::Header h;
      h.stamp(toTimeMsg(got.cam0_ns[acked++]));
      ack.header(h);
      ack.name("bag_check");
      lock.unlock();  // the reader callbacks take `m`; never write while holding it
      acks.write(ack);
      lock.lock();
    }
  });
  ComponentOptions co;
  co.name = "bag_check";
  co.dds = pc;
  co.status_period_s = 0.2;
  StatusReporter status(participant, co);
  status.setState("waiting");
  status.setReadyCheck(
      [&] { return r0.matched() >= 1 && r1.matched() >= 1 && ri.matched() >= 1 && acks.matched() >= 1; });

  std::vector<std::string> args = {kReplay,
                                   "--dataset",
                                   dataset,
                                   "--rate",
                                   "lossless",
                                   "--domain",
                                   std::to_string(pc.domain_id),
                                   "--transport",
                                   "shm",
                                   "--wait-for",
                                   "bag_check",
                                   "--no-progress",
                                   "--duration",
                                   "0.3"};
  if (fs::path(dataset).extension() == ".bag") {  // a bag carries no calibration
    args.push_back("--calib");
    args.push_back(excerpt());
  }
  for (const std::string& t : {topic::kCam0Raw, topic::kCam1Raw, topic::kImu, topic::kFrameAck}) {
    args.push_back("--remap");
    args.push_back(t + ":=" + ownTopic(t));
  }
  const pid_t pid = test::spawnLogged(std::move(args), log, /*append=*/false);
  const int rc = pid > 0 ? 0 : -1;
  EXPECT_EQ(rc, 0) << "cannot spawn " << kReplay;
  auto finish = [&] {
    {
      std::lock_guard<std::mutex> lock(m);
      done = true;
    }
    cv.notify_all();
    acker.join();
  };
  if (rc != 0) {
    finish();
    return got;
  }
  // The replay exits after its reliable writers got every acknowledgment, so
  // when it has exited everything it sent has been delivered to the readers.
  int st = 0;
  EXPECT_EQ(waitpid(pid, &st, 0), pid);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "replay failed, log " << log;
  finish();
  status.stop();
  std::lock_guard<std::mutex> lock(m);
  return got;
}

TEST(ReplayBag, PublishesTheSameMessagesAsTheFolder) {
  if (!fs::exists(kReplay)) GTEST_SKIP() << "lmsckf_replay not built";
  const fs::path dir = fs::temp_directory_path() / ("lmsckf_replay_bag_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string bag = (dir / "excerpt.bag").string();
  writeFolderToBag(excerpt(), bag);

  const Received a = replayAndReceive(excerpt(), (dir / "folder.log").string());
  const Received b = replayAndReceive(bag, (dir / "bag.log").string());
  // The excerpt's 6 stereo frames and its 61 IMU samples of the first 0.3 s (--duration 0.3: lossless mode paces
  // IMU samples by frames only, so the 3 s of IMU past the last frame would outrun the writer's history of 400).
  ASSERT_EQ(a.cam0.size(), 6u);
  ASSERT_EQ(a.cam1.size(), 6u);
  ASSERT_EQ(a.imu.size(), 61u);
  ASSERT_EQ(b.cam0.size(), a.cam0.size());
  ASSERT_EQ(b.cam1.size(), a.cam1.size());
  ASSERT_EQ(b.imu.size(), a.imu.size());
  EXPECT_EQ(b.cam0_ns, a.cam0_ns);
  EXPECT_EQ(b.cam1_ns, a.cam1_ns);
  for (size_t k = 0; k < a.cam0.size(); ++k) {
    EXPECT_EQ(a.cam0[k].size(), 752u * 480u + 8u);
    EXPECT_TRUE(a.cam0[k] == b.cam0[k]) << "cam0 frame " << k;
    EXPECT_TRUE(a.cam1[k] == b.cam1[k]) << "cam1 frame " << k;
  }
  for (size_t k = 0; k < a.imu.size(); ++k) {
    EXPECT_EQ(a.imu[k].t_ns, b.imu[k].t_ns) << k;
    EXPECT_EQ(a.imu[k].gyro_radps, b.imu[k].gyro_radps) << k;  // exact doubles
    EXPECT_EQ(a.imu[k].acc_mps2, b.imu[k].acc_mps2) << k;
  }
  fs::remove_all(dir);
}

/// "N frames ... M IMU samples" of the replay's summary line.
std::pair<long, long> summaryCounts(const std::string& out) {
  std::smatch mt;
  if (!std::regex_search(out, mt, std::regex(R"(replay summary: \S+, (\d+) frames .*\), (\d+) IMU samples)")))
    return {-1, -1};
  return {std::stol(mt[1]), std::stol(mt[2])};
}

TEST(ReplayBag, WindowLoopAndErrorsBehaveAsForTheFolder) {
  if (!fs::exists(kReplay)) GTEST_SKIP() << "lmsckf_replay not built";
  const fs::path dir = fs::temp_directory_path() / ("lmsckf_replay_bag_w_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string bag = (dir / "excerpt.bag").string();
  writeFolderToBag(excerpt(), bag);
  const std::string common = " --rate 20x --no-progress --transport shm --domain " + std::to_string(domainId()) +
                             " --start 0.05 --duration 0.11";
  const test::ToolRun f = test::runTool("lmsckf_replay", "--dataset " + excerpt() + common + " --loop 2");
  const test::ToolRun g =
      test::runTool("lmsckf_replay", "--dataset " + bag + " --calib " + excerpt() + common + " --loop 2");
  ASSERT_EQ(f.rc, 0) << f.out;
  ASSERT_EQ(g.rc, 0) << g.out;
  // Frames at +50, +100, +150 ms and the 23 IMU samples of +50..+160 ms, twice.
  EXPECT_EQ(summaryCounts(f.out), (std::pair<long, long>{6, 46})) << f.out;
  EXPECT_EQ(summaryCounts(g.out), summaryCounts(f.out)) << g.out;

  // A bag without a calibration: a clear error.
  const test::ToolRun no_calib = test::runTool("lmsckf_replay", "--dataset " + bag + common);
  EXPECT_EQ(no_calib.rc, 1) << no_calib.out;
  EXPECT_NE(no_calib.out.find(bag + ": a bag carries no calibration: pass --calib"), std::string::npos) << no_calib.out;
  // A bad bag: a clear error, exit 1, nothing published.
  fs::resize_file(bag, fs::file_size(bag) / 2);
  const test::ToolRun bad = test::runTool("lmsckf_replay", "--dataset " + bag + " --calib euroc" + common);
  EXPECT_EQ(bad.rc, 1) << bad.out;
  EXPECT_NE(bad.out.find("replay: " + bag + ": "), std::string::npos) << bad.out;
  const test::ToolRun calib = test::runTool("lmsckf_replay", "--dataset " + excerpt() + " --calib " + excerpt());
  EXPECT_EQ(calib.rc, 1) << calib.out;
  EXPECT_NE(calib.out.find("applies to a bag only"), std::string::npos) << calib.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lmsckf::dds
