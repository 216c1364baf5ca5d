#include "fuzz_entries.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/config.h"
#include "common/error.h"
#include "dataset/calibration.h"
#include "dataset/euroc_dataset.h"
#include "dataset/ground_truth.h"
#include "pipeline/pipeline_config.h"
#ifdef LMSCKF_FUZZ_WITH_BAG
#include "dataset_bag/rosbag_source.h"
#endif

namespace lmsckf::fuzz {
namespace fs = std::filesystem;

namespace {

void removeScratch() {
  std::error_code ec;
  fs::remove_all(scratchDir(), ec);
}

/// A valid EuRoC folder in the scratch dir (calibration from tests/data, one
/// IMU row, two cam1 rows), whose cam0/data.csv each imageList() input replaces.
const std::string& eurocFolder() {
  static const std::string dir = [] {
    const fs::path mav0 = fs::path(scratchDir()) / "euroc" / "mav0";
    const fs::path src = fs::path(LMSCKF_TEST_DATA_DIR) / "euroc_v101_excerpt" / "mav0";
    for (const char* sub : {"cam0", "cam1", "imu0"}) {
      fs::create_directories(mav0 / sub / "data");
      fs::copy_file(src / sub / "sensor.yaml", mav0 / sub / "sensor.yaml", fs::copy_options::overwrite_existing);
    }
    std::ofstream(mav0 / "imu0" / "data.csv") << "#t,wx,wy,wz,ax,ay,az\n1000,0,0,0,0,0,9.81\n";
    std::ofstream(mav0 / "cam1" / "data.csv") << "#t,file\n1000,1000.png\n50000000,50000000.png\n";
    // Two images that exist (the index checks existence; the replay below reads stamps only).
    std::ofstream(mav0 / "cam0" / "data" / "1000.png");
    std::ofstream(mav0 / "cam1" / "data" / "1000.png");
    return mav0.parent_path().string();
  }();
  return dir;
}

}  // namespace

const std::string& scratchDir() {
  // Never destroyed: removeScratch() runs at exit, after the destructors of
  // statics constructed later than its registration.
  static const std::string* dir = [] {
    // tmpfs when there is one: a fuzzer writes one file per input.
    const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    const fs::path d = base / ("lmsckf_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return new std::string(d.string());
  }();
  static const bool registered = (std::atexit(removeScratch), true);
  (void)registered;
  return *dir;
}

std::string writeScratch(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratchDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error("fuzz: cannot write " + path);
  return path;
}

bool imuCsv(const uint8_t* data, size_t size) {
  const std::string file = writeScratch("imu.csv", data, size);
  ImuCsvReader reader(file);
  bool all_good = true;
  ImuSample s;
  for (;;) {
    try {
      if (!reader.next(s)) break;
    } catch (const InputError& e) {
      // A bad row is skipped (the input policy); a read error ends the stream.
      all_good = false;
      if (e.fault() == InputFault::kUnspecified) break;
    }
  }
  return all_good;
}

bool groundTruth(const uint8_t* data, size_t size) {
  const std::string file = writeScratch("groundtruth.csv", data, size);
  return accepted([&] {
    const GroundTruth gt = loadGroundTruth(file);
    for (size_t i = 1; i < gt.samples.size(); ++i)
      if (gt.samples[i].t_ns <= gt.samples[i - 1].t_ns) throw std::logic_error("ground truth: stamps not increasing");
  });
}

bool imageList(const uint8_t* data, size_t size) {
  const std::string dir = eurocFolder();
  writeScratch("euroc/mav0/cam0/data.csv", data, size);
  return accepted([&] {
    const EurocDataset d = EurocDataset::open(dir);
    const auto pairs = d.stereoPairs();
    if (pairs.size() != d.cam0().size()) throw std::logic_error("image list: one stereo entry per cam0 row expected");
    EurocPlayer::Options o;
    o.load_images = false;
    EurocPlayer player(d, o);
    EurocPlayer::Event e;
    while (player.next(e)) {
    }
  });
}

bool calibration(const uint8_t* data, size_t size) {
  const std::string file = writeScratch("sensor.yaml", data, size);
  const bool camera_ok = accepted([&] {
    const CameraCalibration c = loadCameraCalibration(file, "cam0");
    // What the tracker does with every calibration: pixel <-> normalized.
    const Eigen::Vector2d centre(c.model.cu(), c.model.cv());
    const Eigen::Vector2d x_n = c.model.pixelToNormalized(centre);
    (void)c.model.normalizedToPixel(x_n);
    (void)c.model.project(Eigen::Vector3d(0.1, -0.2, 1.0));
    (void)c.model.unproject(Eigen::Vector2d(0.0, 0.0));
  });
  // The IMU reader sees every input too (it must not crash), but a camera
  // file is the stricter format: its verdict is the entry's.
  (void)accepted([&] { (void)loadImuCalibration(file); });
  return camera_ok;
}

bool config(const uint8_t* data, size_t size) {
  const std::string file = writeScratch("params.yaml", data, size);
  // As a combined file (lmsckf_run, the components) and as one module's own
  // file (launch_cfg/params/<module>.yaml); each parse gets a fresh node, as
  // each program loads the file once.
  bool any = accepted([&] { (void)pipeline::PipelineConfig::fromYamlFile(file); });
  any |= accepted([&] { (void)enhance::EnhanceConfig::fromYaml(ConfigNode::loadFile(file)); });
  any |= accepted([&] { (void)track::TrackerConfig::fromYaml(ConfigNode::loadFile(file)); });
  any |= accepted([&] { (void)bias::GyroBiasConfig::fromYaml(ConfigNode::loadFile(file)); });
  any |= accepted([&] { (void)msckf::MsckfConfig::fromYaml(ConfigNode::loadFile(file)); });
  return any;
}

#ifdef LMSCKF_FUZZ_WITH_BAG
bool rosbag(const uint8_t* data, size_t size) {
  const std::string file = writeScratch("sequence.bag", data, size);
  return accepted([&] {
    const auto source = RosbagSource::open(file);
    auto player = source->play(SequencePlayer::Options{});
    SequencePlayer::Event e;
    for (;;) {
      try {
        if (!player->next(e)) break;
      } catch (const InputError& err) {
        if (err.fault() == InputFault::kUnspecified) throw;
      }
    }
  });
}
#endif

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      {"imu_csv", imuCsv},
      {"ground_truth", groundTruth},
      {"image_list", imageList},
      {"calibration", calibration},
      {"config", config},
#ifdef LMSCKF_FUZZ_WITH_BAG
      {"rosbag", rosbag},
#endif
#ifdef LMSCKF_FUZZ_WITH_DDS
      {"dds_image", ddsImage},
      {"dds_imu", ddsImu},
      {"dds_features", ddsFeatures},
      {"dds_gyro_bias", ddsGyroBias},
      {"dds_odometry", ddsOdometry},
#endif
  };
  return all;
}

}  // namespace lmsckf::fuzz
