// Writes the generated part of the seed corpus (the binary inputs: CDR
// payloads of each DDS message, a tiny ROS 1 bag) into tests/fuzz/corpus:
//   build/bin/fuzz_make_seeds tests/fuzz/corpus
// The text seeds (CSV, YAML) are written by hand or copied from the repo.
#include <fastrtps/rtps/common/SerializedPayload.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "dataset_bag/rosbag_source.h"
#include "dds/conversions.h"
#include "dds/messages.h"
#include "fuzz_entries.h"

namespace fs = std::filesystem;
using namespace lmsckf;

namespace {

template <typename Msg>
void writeCdr(const fs::path& file, Msg msg) {
  typename dds::MsgTraits<Msg>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) throw std::runtime_error("cannot serialize " + file.string());
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(payload.data), payload.length);
}

void writeDdsSeeds(const fs::path& corpus) {
  const int64_t t_ns = 1403715273262142976;
  cv::Mat img(6, 8, CV_8UC1);
  cv::randu(img, 0, 255);
  writeCdr(corpus / "dds_image" / "ok_mono8_8x6.cdr", dds::toImageMsg(img, t_ns, "cam0"));
  writeCdr(corpus / "dds_image" / "ok_empty_right.cdr", dds::emptyImageMsg(t_ns, "cam1"));

  ImuSample s;
  s.t_ns = t_ns;
  s.gyro_radps = Eigen::Vector3d(-0.0021, 0.0175, 0.0775);
  s.acc_mps2 = Eigen::Vector3d(9.087, 0.131, -3.694);
  writeCdr(corpus / "dds_imu" / "ok_euroc_row.cdr", dds::toImuMsg(s, "imu0"));

  FeatureFrame f;
  f.t_ns = t_ns;
  for (uint64_t id = 1; id <= 3; ++id) {
    FeatureObservation o;
    o.id = id;
    o.age = static_cast<uint32_t>(id);
    o.xy0_norm = Eigen::Vector2d(0.1 * id, -0.05 * id);
    o.uv0_px = Eigen::Vector2d(100.0 + id, 200.0 - id);
    o.has_cam1 = id != 2;
    o.xy1_norm = o.xy0_norm - Eigen::Vector2d(0.02, 0.0);
    o.uv1_px = o.uv0_px - Eigen::Vector2d(9.0, 0.0);
    f.features.push_back(o);
  }
  writeCdr(corpus / "dds_features" / "ok_three_tracks.cdr", dds::toFeaturesMsg(f, "cam0"));

  GyroBiasEstimate b;
  b.t_ns = t_ns;
  b.bias_radps = Eigen::Vector3d(-0.0022, 0.0215, 0.077);
  b.valid = true;
  writeCdr(corpus / "dds_gyro_bias" / "ok_converged.cdr", dds::toGyroBiasMsg(b, "imu0"));

  OdometryEstimate o;
  o.t_ns = t_ns;
  o.p_W_B = Eigen::Vector3d(0.88, 2.18, 0.95);
  o.q_W_B_hamilton = Eigen::Quaterniond(0.069, -0.824, -0.107, -0.552).normalized();
  o.v_B_mps = Eigen::Vector3d(0.1, 0.0, -0.02);
  writeCdr(corpus / "dds_odometry" / "ok_pose.cdr", dds::toOdometryMsg(o, "world", "body"));
}

/// A EuRoC folder with 16x12 images (3 stereo frames, 20 IMU rows) written as a bag.
void writeBagSeed(const fs::path& corpus) {
  const fs::path src = fs::path(LMSCKF_TEST_DATA_DIR) / "euroc_v101_excerpt" / "mav0";
  const fs::path mav0 = fs::path(fuzz::scratchDir()) / "tiny" / "mav0";
  for (const char* cam : {"cam0", "cam1"}) {
    fs::create_directories(mav0 / cam / "data");
    std::ifstream in(src / cam / "sensor.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::ofstream(mav0 / cam / "sensor.yaml")
        << std::regex_replace(text.str(), std::regex("resolution: \\[752, 480\\]"), "resolution: [16, 12]");
    std::ofstream list(mav0 / cam / "data.csv");
    for (int k = 0; k < 3; ++k) {
      const int64_t t_ns = 1403715273262142976 + k * 50000000LL;
      cv::Mat img(12, 16, CV_8UC1, cv::Scalar(40 * k + 20));
      cv::imwrite((mav0 / cam / "data" / (std::to_string(t_ns) + ".png")).string(), img);
      list << t_ns << "," << t_ns << ".png\n";
    }
  }
  fs::create_directories(mav0 / "imu0");
  fs::copy_file(src / "imu0" / "sensor.yaml", mav0 / "imu0" / "sensor.yaml", fs::copy_options::overwrite_existing);
  std::ofstream imu(mav0 / "imu0" / "data.csv");
  for (int k = 0; k < 20; ++k) imu << 1403715273262142976 + k * 5000000LL << ",0.001,0.017,0.077,9.08,0.13,-3.69\n";
  imu.close();
  fs::create_directories(corpus / "rosbag");
  const auto sum = writeFolderToBag(mav0.parent_path().string(), (corpus / "rosbag" / "ok_tiny.bag").string());
  std::cout << "rosbag: " << sum.cam0 << " cam0, " << sum.cam1 << " cam1, " << sum.imu << " IMU messages\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_seeds <corpus dir>\n";
    return 2;
  }
  try {
    writeDdsSeeds(argv[1]);
    writeBagSeed(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "fuzz_make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
