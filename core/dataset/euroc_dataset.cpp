#include "dataset/euroc_dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "common/error.h"
#include "common/input_check.h"
#include "dataset/csv_line.h"

namespace lmsckf {
namespace fs = std::filesystem;

// ---------------------------------------------------------------- IMU stream
ImuCsvReader::ImuCsvReader(const std::string& csv_file) : file_(csv_file), in_(csv_file) {
  if (!in_) throw InputError(csv_file, "cannot open IMU file");
}

bool ImuCsvReader::next(ImuSample& out) {
  std::string raw;
  while (std::getline(in_, raw)) {
    ++line_;
    if (csv::isCommentOrBlank(raw)) continue;
    const auto f = csv::split(csv::trim(raw), ',');
    if (f.size() != 7)
      throw InputError(file_, line_,
                       "expected 7 columns (t, gyro xyz, acc xyz), got " + std::to_string(f.size()) +
                           (f.size() < 7 ? " (truncated row?)" : ""),
                       InputFault::kMalformed);
    ImuSample s;
    s.t_ns = csv::parseInt64(f[0], file_, line_, "timestamp");
    static const char* kCols[6] = {"w_x", "w_y", "w_z", "a_x", "a_y", "a_z"};
    for (size_t i = 0; i < 3; ++i) {
      s.gyro_radps(static_cast<int>(i)) = csv::parseDouble(f[1 + i], file_, line_, kCols[i]);
      s.acc_mps2(static_cast<int>(i)) = csv::parseDouble(f[4 + i], file_, line_, kCols[3 + i]);
    }
    // A rejected row leaves last_t_ns_ at the last accepted one: the next row is checked against it.
    checkIncreasing(s.t_ns, last_t_ns_, file_, line_);
    last_t_ns_ = s.t_ns;
    out = s;
    return true;
  }
  if (in_.bad() && !failed_) {
    failed_ = true;  // reported once; the stream then ends
    throw InputError(file_, line_, "read error");
  }
  return false;
}

// ------------------------------------------------------------------- images
cv::Mat loadMonoImage(const std::string& path, int expected_width, int expected_height) {
  if (!fs::exists(path)) throw InputError(path, "image file missing", InputFault::kUndecodable);
  cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw InputError(path, "cannot decode image (corrupt or not an image)", InputFault::kUndecodable);
  if (img.depth() != CV_8U)
    throw InputError(path, "expected 8-bit pixels (mono8), got depth " + std::to_string(img.depth()),
                     InputFault::kWrongFormat);
  if (img.channels() == 3) {
    cv::Mat grey;
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    img = grey;
  } else if (img.channels() != 1) {
    throw InputError(path, "expected a mono8 image, got " + std::to_string(img.channels()) + " channels",
                     InputFault::kWrongFormat);
  }
  checkMonoImage(img, expected_width, expected_height, path);
  return img;
}

namespace {

std::vector<ImageEntry> readImageIndex(const std::string& cam_dir, std::vector<std::string>& warnings) {
  const std::string csv_file = cam_dir + "/data.csv";
  std::ifstream in(csv_file);
  if (!in) throw InputError(csv_file, "cannot open image index");
  std::vector<ImageEntry> rows;
  std::string raw;
  long line = 0;
  size_t missing = 0;
  while (std::getline(in, raw)) {
    ++line;
    if (csv::isCommentOrBlank(raw)) continue;
    const auto f = csv::split(csv::trim(raw), ',');
    if (f.size() != 2 || f[1].empty())
      throw InputError(csv_file, line, "expected 2 columns (timestamp, filename), got " + std::to_string(f.size()));
    ImageEntry e;
    e.t_ns = csv::parseInt64(f[0], csv_file, line, "timestamp");
    if (!rows.empty() && e.t_ns <= rows.back().t_ns)
      throw InputError(csv_file, line, "timestamp " + f[0] + " does not increase");
    e.path = cam_dir + "/data/" + f[1];
    e.exists = fs::is_regular_file(e.path);
    if (!e.exists) {
      if (missing < 5) warnings.push_back(csv_file + ":" + std::to_string(line) + ": image file missing: " + e.path);
      ++missing;
    }
    rows.push_back(std::move(e));
  }
  if (missing > 5) warnings.push_back(csv_file + ": " + std::to_string(missing) + " image files missing in all");
  return rows;
}

}  // namespace

// ------------------------------------------------------------------ dataset
EurocDataset EurocDataset::open(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "dataset folder does not exist");
  EurocDataset d;
  if (fs::is_directory(fs::path(dir) / "mav0"))
    d.mav0_ = (fs::path(dir) / "mav0").string();
  else if (fs::is_directory(fs::path(dir) / "cam0"))
    d.mav0_ = dir;
  else
    throw InputError(dir, "not a EuRoC ASL folder: no mav0/ (or cam0/) inside");
  for (const char* sub : {"cam0", "cam1", "imu0"}) {
    if (!fs::is_directory(fs::path(d.mav0_) / sub)) throw InputError(d.mav0_ + "/" + sub, "folder missing");
  }
  d.calib_ = loadStereoCalibration(d.mav0_);
  d.cam0_ = readImageIndex(d.mav0_ + "/cam0", d.warnings_);
  d.cam1_ = readImageIndex(d.mav0_ + "/cam1", d.warnings_);
  if (d.cam0_.empty()) throw InputError(d.mav0_ + "/cam0/data.csv", "no image rows");
  if (!fs::is_regular_file(d.imuCsv())) throw InputError(d.imuCsv(), "IMU file missing");
  return d;
}

namespace {

/// |a - b| without overflow (a CSV may hold any int64 stamp; the exact difference fits uint64).
uint64_t absDiff(int64_t a, int64_t b) {
  return a > b ? static_cast<uint64_t>(a) - static_cast<uint64_t>(b)
               : static_cast<uint64_t>(b) - static_cast<uint64_t>(a);
}

}  // namespace

std::vector<StereoEntry> EurocDataset::stereoPairs(int64_t tolerance_ns) const {
  std::vector<StereoEntry> out;
  out.reserve(cam0_.size());
  const uint64_t tol = static_cast<uint64_t>(std::max<int64_t>(tolerance_ns, 0));
  size_t j = 0;
  for (const auto& left : cam0_) {
    StereoEntry e;
    e.t_ns = left.t_ns;
    e.cam0 = left;
    while (j < cam1_.size() && cam1_[j].t_ns < left.t_ns && absDiff(cam1_[j].t_ns, left.t_ns) > tol) ++j;
    if (j < cam1_.size() && absDiff(cam1_[j].t_ns, left.t_ns) <= tol) e.cam1 = cam1_[j];
    out.push_back(std::move(e));
  }
  return out;
}

bool EurocDataset::hasGroundTruth() const {
  return fs::is_regular_file(groundTruthCsv());
}

GroundTruth EurocDataset::loadGroundTruth() const {
  return lmsckf::loadGroundTruth(groundTruthCsv());
}

// ------------------------------------------------------------------- player
EurocPlayer::EurocPlayer(const EurocDataset& dataset, Options options)
    : dataset_(&dataset), options_(options), imu_(dataset.imuCsv()) {
  for (auto& p : dataset.stereoPairs()) {
    if (p.t_ns < options_.start_ns || p.t_ns > options_.end_ns) continue;
    if (!p.cam0.exists) continue;  // reported by EurocDataset::warnings()
    pairs_.push_back(std::move(p));
  }
}

void EurocPlayer::readImuAhead() {
  // Keep one IMU sample of look-ahead so events merge in timestamp order.
  while (!pending_imu_ && !imu_done_) {
    ImuSample s;
    if (!imu_.next(s)) {
      imu_done_ = true;
      break;
    }
    if (s.t_ns < options_.start_ns) continue;
    if (s.t_ns > options_.end_ns) {
      imu_done_ = true;
      break;
    }
    pending_imu_ = s;
  }
}

void EurocPlayer::loadImages(const StereoEntry& p, StereoImages& out) const {
  const auto& m = dataset_->calibration().cam0.model;
  out.cam0 = loadMonoImage(p.cam0.path, m.width(), m.height());
  if (p.cam1 && p.cam1->exists) out.cam1 = loadMonoImage(p.cam1->path, m.width(), m.height());
}

void EurocPlayer::prefetchNextFrame() {
  if (!options_.load_images || next_pair_ >= pairs_.size() || prefetched_pair_ == next_pair_) return;
  try {
    readImuAhead();
  } catch (const InputError&) {
    deferred_error_ = std::current_exception();  // the caller's next() gets it, at the same point as before
    return;
  }
  if (pending_imu_ && pending_imu_->t_ns <= pairs_[next_pair_].t_ns) return;  // not the next event yet
  StereoImages images;
  try {
    loadImages(pairs_[next_pair_], images);
  } catch (const InputError&) {
    return;  // thrown again, in order, by the next() that returns this frame
  }
  prefetched_ = std::move(images);
  prefetched_pair_ = next_pair_;
}

bool EurocPlayer::next(Event& out) {
  if (deferred_error_) std::rethrow_exception(std::exchange(deferred_error_, nullptr));
  readImuAhead();
  const bool have_frame = next_pair_ < pairs_.size();
  if (!pending_imu_ && !have_frame) return false;
  if (pending_imu_ && (!have_frame || pending_imu_->t_ns <= pairs_[next_pair_].t_ns)) {
    out.kind = Event::Kind::kImu;
    out.imu = *pending_imu_;
    pending_imu_.reset();
    prefetchNextFrame();
    return true;
  }
  const size_t k = next_pair_++;
  const StereoEntry& p = pairs_[k];
  out.kind = Event::Kind::kStereo;
  out.stereo = StereoImages{};
  out.stereo.t_ns = p.t_ns;
  if (options_.load_images) {
    if (prefetched_pair_ == k) {
      out.stereo.cam0 = std::move(prefetched_.cam0);
      out.stereo.cam1 = std::move(prefetched_.cam1);
      prefetched_pair_.reset();
    } else {
      loadImages(p, out.stereo);
    }
  }
  return true;
}

}  // namespace lmsckf
