// lmsckf_dataset_info <dir>: validates a EuRoC ASL folder and prints a summary
// (sensors, rates, time span, frame and IMU counts, gaps, missing files,
// ground-truth coverage). Exits 1 with a message naming the bad file when the
// dataset is malformed, 0 otherwise (warnings do not fail it).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "common/error.h"
#include "dataset/euroc_dataset.h"

namespace {

using lmsckf::toSeconds;

struct StreamStats {
  size_t count = 0;
  int64_t first = 0, last = 0;
  double median_dt_s = 0.0;
  size_t gaps = 0;  // intervals > 1.5x the median
  double max_gap_s = 0.0;
};

StreamStats stats(const std::vector<int64_t>& t) {
  StreamStats s;
  s.count = t.size();
  if (t.empty()) return s;
  s.first = t.front();
  s.last = t.back();
  if (t.size() < 2) return s;
  std::vector<int64_t> dt(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) dt[i - 1] = t[i] - t[i - 1];
  std::vector<int64_t> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const int64_t med = sorted[sorted.size() / 2];
  s.median_dt_s = toSeconds(med);
  for (int64_t d : dt) {
    if (d > med * 3 / 2) {
      ++s.gaps;
      s.max_gap_s = std::max(s.max_gap_s, toSeconds(d));
    }
  }
  return s;
}

void printStream(const char* name, const StreamStats& s, double nominal_hz) {
  const double span = toSeconds(s.last - s.first);
  std::printf("  %-6s %7zu samples  %8.3f s  measured %7.2f Hz (sensor.yaml %.0f Hz)  gaps %zu", name, s.count, span,
              s.median_dt_s > 0 ? 1.0 / s.median_dt_s : 0.0, nominal_hz, s.gaps);
  if (s.gaps) std::printf(" (longest %.3f s)", s.max_gap_s);
  std::printf("\n");
}

std::string stamp(int64_t t_ns) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%lld.%09lld", static_cast<long long>(t_ns / 1000000000LL),
                static_cast<long long>(t_ns % 1000000000LL));
  return buf;
}

/// Decodes images (all with --full, else first/middle/last of each camera)
/// so that a corrupt or wrongly sized PNG is caught; returns how many.
size_t checkImages(const std::vector<lmsckf::ImageEntry>& rows, const lmsckf::CameraModel& m, bool full) {
  std::vector<const lmsckf::ImageEntry*> present;
  for (const auto& e : rows)
    if (e.exists) present.push_back(&e);
  if (present.empty()) return 0;
  std::vector<size_t> idx;
  if (full) {
    for (size_t i = 0; i < present.size(); ++i) idx.push_back(i);
  } else {
    idx = {0, present.size() / 2, present.size() - 1};
  }
  for (size_t i : idx) lmsckf::loadMonoImage(present[i]->path, m.width(), m.height());
  return idx.size();
}

int usage() {
  std::fprintf(stderr,
               "usage: lmsckf_dataset_info <dataset_dir> [--full]\n"
               "  Validates a EuRoC ASL folder (<dir>/mav0/...) and prints a summary.\n"
               "  --full  decode every image (default: first, middle and last of each camera)\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir;
  bool full = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--full") == 0)
      full = true;
    else if (argv[i][0] == '-' || !dir.empty())
      return usage();
    else
      dir = argv[i];
  }
  if (dir.empty()) return usage();
  try {
    const lmsckf::EurocDataset d = lmsckf::EurocDataset::open(dir);
    const auto& c = d.calibration();
    std::printf("dataset   %s\n", d.mav0Dir().c_str());
    std::printf("sensors\n");
    for (const auto* cam : {&c.cam0, &c.cam1}) {
      const auto& m = cam->model;
      const Eigen::Vector3d p = cam->T_B_C.translation();
      std::printf("  %s   %dx%d pinhole %s  f=(%.2f, %.2f) c=(%.2f, %.2f)  p_B_C=(%.4f, %.4f, %.4f) m\n",
                  cam->name.c_str(), m.width(), m.height(), lmsckf::toString(m.distortionModel()).c_str(), m.fu(),
                  m.fv(), m.cu(), m.cv(), p.x(), p.y(), p.z());
    }
    std::printf("  imu0   %.0f Hz  gyro noise %.3e rad/s/sqrtHz, acc noise %.3e m/s^2/sqrtHz\n", c.imu.rate_hz,
                c.imu.gyro_noise_density, c.imu.acc_noise_density);
    std::printf("  stereo baseline %.4f m\n", c.T_C1_C0().translation().norm());

    std::vector<int64_t> t0, t1, ti;
    size_t miss0 = 0, miss1 = 0;
    for (const auto& e : d.cam0()) t0.push_back(e.t_ns), miss0 += e.exists ? 0 : 1;
    for (const auto& e : d.cam1()) t1.push_back(e.t_ns), miss1 += e.exists ? 0 : 1;
    lmsckf::ImuCsvReader imu = d.openImu();  // validates every row
    lmsckf::ImuSample s;
    while (imu.next(s)) ti.push_back(s.t_ns);
    if (ti.empty()) throw lmsckf::InputError(d.imuCsv(), "no IMU rows");

    std::printf("streams\n");
    printStream("cam0", stats(t0), c.cam0.rate_hz);
    printStream("cam1", stats(t1), c.cam1.rate_hz);
    printStream("imu0", stats(ti), c.imu.rate_hz);
    const auto pairs = d.stereoPairs();
    size_t stereo = 0;
    for (const auto& p : pairs) stereo += (p.cam0.exists && p.cam1 && p.cam1->exists) ? 1 : 0;
    std::printf("frames    %zu stereo pairs complete of %zu left rows; missing images: cam0 %zu, cam1 %zu\n", stereo,
                pairs.size(), miss0, miss1);
    const size_t decoded = checkImages(d.cam0(), c.cam0.model, full) + checkImages(d.cam1(), c.cam1.model, full);
    std::printf("images    %zu decoded and checked (mono8, %dx%d)%s\n", decoded, c.cam0.model.width(),
                c.cam0.model.height(), full ? "" : "; --full checks all");
    std::printf("time      first image %s s, last %s s; IMU %s .. %s s\n", stamp(t0.front()).c_str(),
                stamp(t0.back()).c_str(), stamp(ti.front()).c_str(), stamp(ti.back()).c_str());
    if (ti.front() > t0.front() || ti.back() < t0.back())
      std::printf("warning   IMU does not cover the whole image span\n");
    if (d.hasGroundTruth()) {
      const lmsckf::GroundTruth gt = d.loadGroundTruth();
      const int64_t a = std::max(gt.samples.front().t_ns, t0.front());
      const int64_t b = std::min(gt.samples.back().t_ns, t0.back());
      const double cover =
          t0.back() > t0.front() ? std::max(0.0, toSeconds(b - a)) / toSeconds(t0.back() - t0.front()) : 1.0;
      std::printf("truth     %zu poses%s, %.3f .. %.3f s, covers %.1f %% of the image span\n", gt.samples.size(),
                  gt.has_velocity_and_biases ? " with velocity and biases" : "", toSeconds(gt.samples.front().t_ns),
                  toSeconds(gt.samples.back().t_ns), 100.0 * cover);
    } else {
      std::printf("truth     none (no state_groundtruth_estimate0/data.csv)\n");
    }
    for (const auto& w : d.warnings()) std::printf("warning   %s\n", w.c_str());
    std::printf("result    OK%s\n", d.warnings().empty() ? "" : " (with warnings)");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lmsckf_dataset_info: invalid dataset: %s\n", e.what());
    return 1;
  }
}
