// lmsckf_folder_to_bag --dataset DIR --out FILE.bag: writes a EuRoC-layout
// folder into a ROS 1 bag as EuRoC ships its sequences (/cam0/image_raw,
// /cam1/image_raw as sensor_msgs/Image mono8, /imu0 as sensor_msgs/Imu;
// header stamp = bag time). Images that cannot be read are reported and left
// out (the replay skips them as well). Exit 0 on success, 1 on bad input.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "common/error.h"
#include "dataset_bag/rosbag_source.h"

namespace {

int usage() {
  std::fprintf(stderr, "usage: lmsckf_folder_to_bag --dataset DIR --out FILE.bag [--force]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dataset_dir, out;
  bool force = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dataset" && i + 1 < argc)
      dataset_dir = argv[++i];
    else if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--force")
      force = true;
    else
      return usage();
  }
  if (dataset_dir.empty() || out.empty()) return usage();
  try {
    if (std::filesystem::exists(out) && !force) throw lmsckf::InputError(out, "exists (pass --force to replace it)");
    const lmsckf::BagWriteSummary s = lmsckf::writeFolderToBag(dataset_dir, out);
    for (const auto& m : s.skipped) std::fprintf(stderr, "folder_to_bag: skipped: %s\n", m.c_str());
    std::printf("folder_to_bag: wrote %s: %zu cam0 + %zu cam1 images, %zu IMU samples (%zu images skipped)\n",
                out.c_str(), s.cam0, s.cam1, s.imu, s.skipped.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "folder_to_bag: %s\n", e.what());
    return 1;
  }
}
