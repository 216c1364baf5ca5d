// A EuRoC folder written into a ROS 1 bag (with rosbag_storage, EuRoC's topics
// and types) plays back through the SequenceSource interface exactly like the
// folder: same events, stamps, image bytes and IMU values; bad bags are
// rejected with an InputError naming the bag and the topic.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/error.h"
#include "common/run_tool.h"
#include "common/test_paths.h"
#include "dataset/sequence_source.h"
#include "dataset_bag/rosbag_source.h"
#include "synth/generator.h"

namespace lmsckf {
namespace {
namespace fs = std::filesystem;

fs::path tempPath(const std::string& name) {
  return fs::temp_directory_path() / ("lmsckf_test_bag_" + std::to_string(::getpid()) + "_" + name);
}
std::string excerpt() {
  return test::testDataDir() + "/euroc_v101_excerpt";
}

/// Every event of one pass, images as bytes.
struct Recorded {
  std::vector<SequencePlayer::Event::Kind> kinds;
  std::vector<int64_t> t_ns;
  std::vector<ImuSample> imu;
  std::vector<std::string> cam0, cam1;  ///< "" for a missing right image
};

std::string bytesOf(const cv::Mat& m) {
  if (m.empty()) return {};
  EXPECT_EQ(m.type(), CV_8UC1);
  std::string s = std::to_string(m.cols) + "x" + std::to_string(m.rows) + ":";
  for (int r = 0; r < m.rows; ++r) s.append(reinterpret_cast<const char*>(m.ptr(r)), static_cast<size_t>(m.cols));
  return s;
}

Recorded record(const SequenceSource& src, const SequencePlayer::Options& o = {}) {
  Recorded out;
  auto player = src.play(o);
  SequencePlayer::Event e;
  while (player->next(e)) {
    out.kinds.push_back(e.kind);
    if (e.kind == SequencePlayer::Event::Kind::kImu) {
      out.t_ns.push_back(e.imu.t_ns);
      out.imu.push_back(e.imu);
    } else {
      out.t_ns.push_back(e.stereo.t_ns);
      out.cam0.push_back(bytesOf(e.stereo.cam0));
      out.cam1.push_back(bytesOf(e.stereo.cam1));
    }
  }
  EXPECT_EQ(player->framesDone(), player->framesTotal());
  return out;
}

void expectIdentical(const Recorded& a, const Recorded& b) {
  ASSERT_EQ(a.kinds.size(), b.kinds.size());
  ASSERT_EQ(a.cam0.size(), b.cam0.size());
  ASSERT_EQ(a.imu.size(), b.imu.size());
  for (size_t k = 0; k < a.kinds.size(); ++k) {
    EXPECT_EQ(a.kinds[k], b.kinds[k]) << "event " << k;
    EXPECT_EQ(a.t_ns[k], b.t_ns[k]) << "event " << k;
  }
  for (size_t k = 0; k < a.imu.size(); ++k) {
    for (int i = 0; i < 3; ++i) {  // bit-identical doubles: the bag stores the parsed CSV values as float64
      EXPECT_EQ(a.imu[k].gyro_radps(i), b.imu[k].gyro_radps(i)) << "imu " << k;
      EXPECT_EQ(a.imu[k].acc_mps2(i), b.imu[k].acc_mps2(i)) << "imu " << k;
    }
  }
  for (size_t k = 0; k < a.cam0.size(); ++k) {
    EXPECT_TRUE(a.cam0[k] == b.cam0[k]) << "cam0 of frame " << k;
    EXPECT_TRUE(a.cam1[k] == b.cam1[k]) << "cam1 of frame " << k;
  }
}

TEST(RosbagSource, RealExcerptBagPlaysLikeTheFolder) {
  const fs::path bag = tempPath("excerpt.bag");
  const BagWriteSummary w = writeFolderToBag(excerpt(), bag.string());
  EXPECT_EQ(w.cam0, 6u);
  EXPECT_EQ(w.cam1, 6u);  // cam1/data.csv has a 7th row whose PNG is missing
  EXPECT_EQ(w.imu, 600u);
  EXPECT_TRUE(w.skipped.empty());

  const EurocFolderSource folder(excerpt());
  const auto src = RosbagSource::open(bag.string());
  EXPECT_EQ(src->frameStamps(), folder.frameStamps());
  EXPECT_EQ(src->cam1Count(), 6u);
  EXPECT_EQ(src->imuCount(), 600u);
  EXPECT_EQ(src->imageWidth(), 752);
  EXPECT_EQ(src->imageHeight(), 480);

  const Recorded a = record(folder), b = record(*src);
  EXPECT_EQ(a.cam0.size(), 6u);
  EXPECT_EQ(a.imu.size(), 600u);
  expectIdentical(a, b);
  EXPECT_EQ(b.cam0[0].size(), 752u * 480u + 8u);  // "752x480:" + pixels

  // A window (the replay's --start/--duration) selects the same events.
  SequencePlayer::Options o;
  o.start_ns = folder.frameStamps()[1];
  o.end_ns = folder.frameStamps()[4] - 1;
  const Recorded wa = record(folder, o), wb = record(*src, o);
  EXPECT_EQ(wa.cam0.size(), 3u);
  EXPECT_EQ(wa.imu.size(), 30u);  // 200 Hz over 3 frame intervals of 50 ms
  expectIdentical(wa, wb);
  // Stamps only (load_images = false).
  o = {};
  o.load_images = false;
  const Recorded sa = record(folder, o), sb = record(*src, o);
  expectIdentical(sa, sb);
  EXPECT_TRUE(sb.cam0[0].empty());
  fs::remove(bag);
}

TEST(RosbagSource, RealMicroSequenceBagPlaysLikeTheFolder) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const std::string dir = shared + "/euroc_v101_micro";
  const fs::path bag = tempPath("micro.bag");
  const BagWriteSummary w = writeFolderToBag(dir, bag.string());
  const EurocFolderSource folder(dir);
  const auto src = RosbagSource::open(bag.string());
  EXPECT_EQ(w.cam0, folder.dataset().cam0().size());
  EXPECT_EQ(src->frameStamps(), folder.frameStamps());
  const Recorded a = record(folder), b = record(*src);
  EXPECT_GT(a.cam0.size(), 50u);
  EXPECT_EQ(a.imu.size(), w.imu);
  expectIdentical(a, b);
  fs::remove(bag);
}

TEST(RosbagSource, SyntheticClipBagFromTheToolPlaysLikeTheFolder) {
  const fs::path dir = tempPath("synth"), bag = tempPath("synth.bag");
  fs::remove_all(dir);
  synth::SynthConfig c;
  c.builtin = "demo";
  c.duration_s = 0.5;
  c.difficulty = "none";
  c.threads = 2;
  const synth::GenerateSummary g = synth::generate(c, dir.string());
  ASSERT_EQ(g.frames, 11u);
  ASSERT_EQ(g.imu_samples, 101u);

  const std::string tool = "lmsckf_folder_to_bag";
  if (!fs::exists(fs::path(test::binDir()) / tool)) GTEST_SKIP() << tool << " not built";
  const test::ToolRun r = test::runTool(tool, "--dataset " + dir.string() + " --out " + bag.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("11 cam0 + 11 cam1 images, 101 IMU samples (0 images skipped)"), std::string::npos) << r.out;
  // An existing output is not overwritten without --force.
  const test::ToolRun again = test::runTool(tool, "--dataset " + dir.string() + " --out " + bag.string());
  EXPECT_EQ(again.rc, 1);
  EXPECT_NE(again.out.find("--force"), std::string::npos) << again.out;

  const auto folder = openSequence(dir.string());
  const auto src = openSequence(bag.string(), dir.string());  // the clip's calibration fixes the size
  const Recorded a = record(*folder), b = record(*src);
  EXPECT_EQ(a.cam0.size(), 11u);
  EXPECT_EQ(a.imu.size(), 101u);
  expectIdentical(a, b);
  fs::remove_all(dir);
  fs::remove(bag);
}

// ------------------------------------------------------------------ bad bags
class BadBag : public ::testing::Test {
 protected:
  void SetUp() override {
    bag_ = tempPath(::testing::UnitTest::GetInstance()->current_test_info()->name()).string() + ".bag";
  }
  void TearDown() override { fs::remove(bag_); }

  static sensor_msgs::Image image(int64_t t_ns, int w = 8, int h = 4, const std::string& enc = "mono8") {
    sensor_msgs::Image m;
    m.header.stamp.fromNSec(static_cast<uint64_t>(t_ns));
    m.width = static_cast<uint32_t>(w);
    m.height = static_cast<uint32_t>(h);
    m.encoding = enc;
    m.step = static_cast<uint32_t>(w);
    m.data.assign(static_cast<size_t>(w * h), 100);
    return m;
  }
  static sensor_msgs::Imu imu(int64_t t_ns, double gyro_x = 0.0) {
    sensor_msgs::Imu m;
    m.header.stamp.fromNSec(static_cast<uint64_t>(t_ns));
    m.angular_velocity.x = gyro_x;
    m.linear_acceleration.z = 9.81;
    return m;
  }
  /// A small valid bag (3 frames, 9 IMU samples); `edit` may change messages before they are written.
  struct Content {
    std::vector<std::pair<std::string, sensor_msgs::Image>> images;
    std::vector<sensor_msgs::Imu> imus;
  };
  static Content valid() {
    Content c;
    const int64_t t0 = 1'000'000'000'000;
    for (int k = 0; k < 3; ++k) {
      c.images.push_back({"/cam0/image_raw", image(t0 + k * 50'000'000)});
      c.images.push_back({"/cam1/image_raw", image(t0 + k * 50'000'000 + 1'000'000)});
    }
    for (int k = 0; k < 9; ++k) c.imus.push_back(imu(t0 + k * 16'000'000));
    return c;
  }
  void write(const Content& c) const {
    rosbag::Bag b;
    b.open(bag_, rosbag::bagmode::Write);
    for (const auto& [topic, m] : c.images) b.write(topic, m.header.stamp, m);
    for (const auto& m : c.imus) b.write("/imu0", m.header.stamp, m);
  }
  template <typename F>
  void expectError(F f, std::initializer_list<std::string> needles) const {
    try {
      f();
      ADD_FAILURE() << "no error raised";
    } catch (const InputError& e) {
      for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    }
  }
  void expectOpenError(std::initializer_list<std::string> needles) const {
    expectError([&] { RosbagSource::open(bag_); }, needles);
  }
  std::string bag_;
};

TEST_F(BadBag, ValidSmallBagOpens) {
  write(valid());
  const auto s = RosbagSource::open(bag_);
  EXPECT_EQ(s->frameStamps().size(), 3u);
  EXPECT_EQ(s->imuCount(), 9u);
  EXPECT_EQ(s->imageWidth(), 8);
  EXPECT_TRUE(s->warnings().empty());
  const Recorded r = record(*s);
  ASSERT_EQ(r.cam1.size(), 3u);
  EXPECT_FALSE(r.cam1[2].empty());  // cam1 1 ms after cam0: paired (tolerance 2 ms)
}

TEST_F(BadBag, MissingFileAndNotABag) {
  expectOpenError({bag_, "does not exist"});
  std::ofstream(bag_) << "#timestamp,filename\n1,2.png\n";
  expectOpenError({bag_, "not a readable ROS 1 bag"});
}

TEST_F(BadBag, TruncatedFile) {
  write(valid());
  fs::resize_file(bag_, fs::file_size(bag_) / 2);
  expectOpenError({bag_});
  // Cut right after the file header: no chunk, no index.
  fs::resize_file(bag_, 200);
  expectOpenError({bag_});
}

TEST_F(BadBag, MissingTopic) {
  Content c = valid();
  std::vector<std::pair<std::string, sensor_msgs::Image>> left;
  for (auto& im : c.images)
    if (im.first == "/cam0/image_raw") left.push_back(im);
  c.images = left;
  write(c);
  expectOpenError({bag_, "/cam1/image_raw", "topic missing", "/cam0/image_raw", "/imu0"});
}

TEST_F(BadBag, WrongMessageType) {
  Content c = valid();
  c.imus.clear();
  write(c);
  {
    rosbag::Bag b;
    b.open(bag_, rosbag::bagmode::Append);
    b.write("/imu0", ros::Time(2000, 0), image(2'000'000'000'000));
  }
  expectOpenError({bag_, "/imu0", "sensor_msgs/Image", "expected sensor_msgs/Imu"});
}

TEST_F(BadBag, WrongEncoding) {
  Content c = valid();
  c.images[2].second = image(c.images[2].second.header.stamp.toNSec(), 8, 4, "rgb8");
  c.images[2].second.step = 24;
  c.images[2].second.data.resize(96);
  write(c);
  expectOpenError({bag_, "/cam0/image_raw", "message 1", "'rgb8'", "mono8"});
}

TEST_F(BadBag, WrongImageSize) {
  Content c = valid();
  c.images[3].second = image(c.images[3].second.header.stamp.toNSec(), 8, 5);
  write(c);
  expectOpenError({bag_, "/cam1/image_raw", "message 1", "8x5", "expected 8x4"});
  // Against a calibration: EuRoC's 752x480.
  write(valid());
  expectError([&] { openSequence(bag_, excerpt()); }, {bag_, "/cam0/image_raw", "8x4", "752x480 (calibration)"});
}

TEST_F(BadBag, DataLengthDoesNotFitStep) {
  Content c = valid();
  c.images[0].second.data.resize(31);
  write(c);
  expectOpenError({bag_, "/cam0/image_raw", "message 0", "data length 31"});
}

TEST_F(BadBag, NonIncreasingStamps) {
  Content c = valid();
  c.imus[5].header.stamp = c.imus[4].header.stamp;
  write(c);
  expectOpenError({bag_, "/imu0", "message 5", "does not increase"});
  c = valid();
  // Recorded in order, but the header stamp of the third cam0 image goes back.
  c.images[4].second.header.stamp.fromNSec(c.images[0].second.header.stamp.toNSec());
  {
    rosbag::Bag b;
    b.open(bag_, rosbag::bagmode::Write);
    for (size_t k = 0; k < c.images.size(); ++k)
      b.write(c.images[k].first, ros::Time(1000 + static_cast<uint32_t>(k), 0), c.images[k].second);
    for (const auto& m : c.imus) b.write("/imu0", m.header.stamp, m);
  }
  expectOpenError({bag_, "/cam0/image_raw", "message 2", "does not increase"});
}

TEST_F(BadBag, NanImu) {
  Content c = valid();
  c.imus[7] = imu(c.imus[7].header.stamp.toNSec(), std::numeric_limits<double>::quiet_NaN());
  write(c);
  expectOpenError({bag_, "/imu0", "message 7", "non-finite"});
}

TEST_F(BadBag, UnpairedRightImagesWarn) {
  Content c = valid();
  c.images[5].second.header.stamp.fromNSec(c.images[5].second.header.stamp.toNSec() + 2'000'000);  // 3 ms
  write(c);
  const auto s = RosbagSource::open(bag_);
  ASSERT_EQ(s->warnings().size(), 1u);
  EXPECT_NE(s->warnings()[0].find("1 of 3 cam0 images have no cam1 image"), std::string::npos) << s->warnings()[0];
  const Recorded r = record(*s);
  EXPECT_TRUE(r.cam1[2].empty());
  EXPECT_FALSE(r.cam1[1].empty());
}

TEST(OpenSequence, FolderOrBagByPath) {
  EXPECT_NE(dynamic_cast<const EurocFolderSource*>(openSequence(excerpt()).get()), nullptr);
  try {
    openSequence(excerpt(), excerpt());
    ADD_FAILURE() << "no error raised";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("applies to a bag only"), std::string::npos) << e.what();
  }
  try {
    openSequence("/nonexistent/V1_01.bag");
    ADD_FAILURE() << "no error raised";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/V1_01.bag: does not exist"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lmsckf
