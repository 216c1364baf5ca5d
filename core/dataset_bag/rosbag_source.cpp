#include "dataset_bag/rosbag_source.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "common/error.h"
#include "dataset/calibration.h"
#include "dataset/calibration_source.h"

namespace lmsckf {
namespace detail {

// The part of a sensor_msgs/Image before the pixels: deserializing it reads
// the header fields and the data length, so a bag is checked without
// copying its images (the serialized layout is the message's field order).
struct ImageMeta {
  std_msgs::Header header;
  uint32_t height = 0, width = 0;
  std::string encoding;
  uint8_t is_bigendian = 0;
  uint32_t step = 0;
  uint32_t data_size = 0;
};

}  // namespace detail
}  // namespace lmsckf

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<lmsckf::detail::ImageMeta> {
  static const char* value() { return MD5Sum<sensor_msgs::Image>::value(); }
  static const char* value(const lmsckf::detail::ImageMeta&) { return value(); }
};
template <>
struct DataType<lmsckf::detail::ImageMeta> {
  static const char* value() { return DataType<sensor_msgs::Image>::value(); }
  static const char* value(const lmsckf::detail::ImageMeta&) { return value(); }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<lmsckf::detail::ImageMeta> {
  template <typename Stream>
  static void read(Stream& s, lmsckf::detail::ImageMeta& m) {
    s.next(m.header);
    s.next(m.height);
    s.next(m.width);
    s.next(m.encoding);
    s.next(m.is_bigendian);
    s.next(m.step);
    s.next(m.data_size);  // the uint8[] length prefix; the pixels are not read
  }
};
}  // namespace serialization
}  // namespace ros

namespace lmsckf {
namespace fs = std::filesystem;

struct RosbagSource::Impl {
  std::string bag_file;
  RosbagSourceOptions options;
  rosbag::Bag bag;
  std::vector<rosbag::MessageInstance> cam0_msgs, cam1_msgs;
  std::vector<int64_t> cam0_ns, cam1_ns;
  struct Pair {
    int64_t t_ns = 0;
    size_t cam0 = 0;
    std::optional<size_t> cam1;
  };
  std::vector<Pair> pairs;
  std::vector<ImuSample> imu;
  std::vector<std::string> warnings;
  int width = 0, height = 0;

  std::string where(const std::string& topic) const { return bag_file + " topic " + topic; }
  cv::Mat loadImage(const rosbag::MessageInstance& mi, const std::string& topic, int64_t t_ns) const;
};

namespace {

std::string stampText(int64_t t_ns) {
  return "stamp " + std::to_string(t_ns);
}

/// Messages of `topic`, after checking that the bag has it with type `T`.
template <typename T>
std::vector<rosbag::MessageInstance> topicMessages(const RosbagSource::Impl& s, const std::string& topic) {
  rosbag::View all(s.bag);
  std::string present;
  bool found = false;
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    if (c->topic != topic) {
      if (present.find(c->topic + " ") == std::string::npos) present += c->topic + " ";
      continue;
    }
    found = true;
    const std::string want = ros::message_traits::DataType<T>::value();
    if (c->datatype != want || c->md5sum != ros::message_traits::MD5Sum<T>::value())
      throw InputError(s.where(topic), "message type " + c->datatype + " (md5 " + c->md5sum + "), expected " + want);
  }
  if (!found)
    throw InputError(s.where(topic),
                     "topic missing from the bag (topics present: " + (present.empty() ? "none " : present) + ")");
  rosbag::View view(s.bag, rosbag::TopicQuery(topic));
  std::vector<rosbag::MessageInstance> out;
  out.reserve(view.size());
  for (const rosbag::MessageInstance& m : view) out.push_back(m);
  if (out.empty()) throw InputError(s.where(topic), "no messages");
  return out;
}

/// Checks every image header of `msgs` and returns the stamps.
std::vector<int64_t> checkImages(RosbagSource::Impl& s, const std::string& topic,
                                 const std::vector<rosbag::MessageInstance>& msgs) {
  std::vector<int64_t> stamps;
  stamps.reserve(msgs.size());
  for (size_t k = 0; k < msgs.size(); ++k) {
    boost::shared_ptr<detail::ImageMeta> m;
    try {
      m = msgs[k].instantiate<detail::ImageMeta>();
    } catch (const std::exception& e) {
      throw InputError(s.where(topic), "message " + std::to_string(k) + " unreadable: " + e.what());
    }
    if (!m) throw InputError(s.where(topic), "message " + std::to_string(k) + " is not a sensor_msgs/Image");
    const int64_t t_ns = static_cast<int64_t>(m->header.stamp.toNSec());
    const std::string at = "message " + std::to_string(k) + " (" + stampText(t_ns) + "): ";
    if (m->encoding != "mono8") throw InputError(s.where(topic), at + "encoding '" + m->encoding + "', expected mono8");
    if (m->width == 0 || m->height == 0) throw InputError(s.where(topic), at + "empty image");
    if (m->step < m->width || static_cast<uint64_t>(m->data_size) != static_cast<uint64_t>(m->step) * m->height)
      throw InputError(s.where(topic), at + "step " + std::to_string(m->step) + " and data length " +
                                           std::to_string(m->data_size) + " do not fit " + std::to_string(m->width) +
                                           "x" + std::to_string(m->height) + " mono8");
    if (s.width == 0) {
      s.width = static_cast<int>(m->width);
      s.height = static_cast<int>(m->height);
    }
    if (static_cast<int>(m->width) != s.width || static_cast<int>(m->height) != s.height)
      throw InputError(s.where(topic), at + "image is " + std::to_string(m->width) + "x" + std::to_string(m->height) +
                                           ", expected " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                                           (s.options.expected_width > 0 ? " (calibration)" : " (first image)"));
    if (!stamps.empty() && t_ns <= stamps.back())
      throw InputError(s.where(topic), at + "stamp does not increase (previous " + std::to_string(stamps.back()) + ")");
    stamps.push_back(t_ns);
  }
  return stamps;
}

void readImu(RosbagSource::Impl& s) {
  const std::string& topic = s.options.topics.imu;
  const auto msgs = topicMessages<sensor_msgs::Imu>(s, topic);
  s.imu.reserve(msgs.size());
  for (size_t k = 0; k < msgs.size(); ++k) {
    sensor_msgs::Imu::ConstPtr m;
    try {
      m = msgs[k].instantiate<sensor_msgs::Imu>();
    } catch (const std::exception& e) {
      throw InputError(s.where(topic), "message " + std::to_string(k) + " unreadable: " + e.what());
    }
    if (!m) throw InputError(s.where(topic), "message " + std::to_string(k) + " is not a sensor_msgs/Imu");
    ImuSample x;
    x.t_ns = static_cast<int64_t>(m->header.stamp.toNSec());
    x.gyro_radps = Eigen::Vector3d(m->angular_velocity.x, m->angular_velocity.y, m->angular_velocity.z);
    x.acc_mps2 = Eigen::Vector3d(m->linear_acceleration.x, m->linear_acceleration.y, m->linear_acceleration.z);
    const std::string at = "message " + std::to_string(k) + " (" + stampText(x.t_ns) + "): ";
    if (!x.gyro_radps.allFinite() || !x.acc_mps2.allFinite())
      throw InputError(s.where(topic), at + "non-finite angular_velocity or linear_acceleration");
    if (!s.imu.empty() && x.t_ns <= s.imu.back().t_ns)
      throw InputError(s.where(topic),
                       at + "stamp does not increase (previous " + std::to_string(s.imu.back().t_ns) + ")");
    s.imu.push_back(x);
  }
}

class RosbagPlayer : public SequencePlayer {
 public:
  RosbagPlayer(const RosbagSource::Impl& s, const Options& o) : s_(&s), options_(o) {
    for (size_t i = 0; i < s.pairs.size(); ++i)
      if (s.pairs[i].t_ns >= o.start_ns && s.pairs[i].t_ns <= o.end_ns) pairs_.push_back(i);
    next_imu_ = static_cast<size_t>(std::lower_bound(s.imu.begin(), s.imu.end(), o.start_ns,
                                                     [](const ImuSample& a, int64_t t_ns) { return a.t_ns < t_ns; }) -
                                    s.imu.begin());
  }

  bool next(Event& out) override {
    const bool have_imu = next_imu_ < s_->imu.size() && s_->imu[next_imu_].t_ns <= options_.end_ns;
    const bool have_frame = next_pair_ < pairs_.size();
    if (!have_imu && !have_frame) return false;
    if (have_imu && (!have_frame || s_->imu[next_imu_].t_ns <= s_->pairs[pairs_[next_pair_]].t_ns)) {
      out.kind = Event::Kind::kImu;
      out.imu = s_->imu[next_imu_++];
      return true;
    }
    const RosbagSource::Impl::Pair& p = s_->pairs[pairs_[next_pair_++]];
    out.kind = Event::Kind::kStereo;
    out.stereo = StereoImages{};
    out.stereo.t_ns = p.t_ns;
    if (options_.load_images) {
      out.stereo.cam0 = s_->loadImage(s_->cam0_msgs[p.cam0], s_->options.topics.cam0, p.t_ns);
      if (p.cam1)
        out.stereo.cam1 = s_->loadImage(s_->cam1_msgs[*p.cam1], s_->options.topics.cam1, s_->cam1_ns[*p.cam1]);
    }
    return true;
  }
  size_t framesTotal() const override { return pairs_.size(); }
  size_t framesDone() const override { return next_pair_; }

 private:
  const RosbagSource::Impl* s_;
  Options options_;
  std::vector<size_t> pairs_;
  size_t next_pair_ = 0;
  size_t next_imu_ = 0;
};

}  // namespace

cv::Mat RosbagSource::Impl::loadImage(const rosbag::MessageInstance& mi, const std::string& topic, int64_t t_ns) const {
  sensor_msgs::Image::ConstPtr m;
  try {
    m = mi.instantiate<sensor_msgs::Image>();
  } catch (const std::exception& e) {
    throw InputError(where(topic), stampText(t_ns) + ": image unreadable: " + e.what());
  }
  // Checked by open(); a bag changed on disk since then must not crash us.
  if (!m || m->data.size() != static_cast<size_t>(m->step) * m->height || static_cast<int>(m->width) != width ||
      static_cast<int>(m->height) != height)
    throw InputError(where(topic), stampText(t_ns) + ": image changed since the bag was opened");
  cv::Mat img(height, width, CV_8UC1);
  for (int r = 0; r < height; ++r)
    std::memcpy(img.ptr(r), m->data.data() + static_cast<size_t>(r) * m->step, static_cast<size_t>(width));
  return img;
}

std::unique_ptr<RosbagSource> RosbagSource::open(const std::string& bag_file, const RosbagSourceOptions& options) {
  if (!fs::exists(bag_file)) throw InputError(bag_file, "bag file does not exist");
  if (!fs::is_regular_file(bag_file)) throw InputError(bag_file, "not a file (expected a ROS 1 .bag)");
  auto s = std::make_unique<Impl>();
  s->bag_file = bag_file;
  s->options = options;
  s->width = options.expected_width;
  s->height = options.expected_height;
  try {
    s->bag.open(bag_file, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw InputError(bag_file, "the bag has no index (an interrupted recording or a truncated file? `rosbag reindex`)");
  } catch (const std::exception& e) {
    throw InputError(bag_file, std::string("not a readable ROS 1 bag (truncated or another format?): ") + e.what());
  }
  try {
    s->cam0_msgs = topicMessages<sensor_msgs::Image>(*s, options.topics.cam0);
    s->cam1_msgs = topicMessages<sensor_msgs::Image>(*s, options.topics.cam1);
    s->cam0_ns = checkImages(*s, options.topics.cam0, s->cam0_msgs);
    s->cam1_ns = checkImages(*s, options.topics.cam1, s->cam1_msgs);
    readImu(*s);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // rosbag's own exceptions (a damaged chunk or index)
    throw InputError(bag_file, std::string("cannot read the bag: ") + e.what());
  }
  // Pairing exactly as EurocDataset::stereoPairs.
  size_t j = 0, unpaired = 0;
  for (size_t i = 0; i < s->cam0_ns.size(); ++i) {
    Impl::Pair p;
    p.t_ns = s->cam0_ns[i];
    p.cam0 = i;
    const int64_t tol = options.stereo_tolerance_ns;
    while (j < s->cam1_ns.size() && s->cam1_ns[j] < p.t_ns - tol) ++j;
    if (j < s->cam1_ns.size() && std::llabs(s->cam1_ns[j] - p.t_ns) <= tol)
      p.cam1 = j;
    else
      ++unpaired;
    s->pairs.push_back(p);
  }
  if (unpaired > 0)
    s->warnings.push_back(s->where(options.topics.cam1) + ": " + std::to_string(unpaired) + " of " +
                          std::to_string(s->cam0_ns.size()) + " cam0 images have no cam1 image within " +
                          std::to_string(options.stereo_tolerance_ns / 1000) + " us (sent without right image)");
  return std::unique_ptr<RosbagSource>(new RosbagSource(std::move(s)));
}

RosbagSource::RosbagSource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RosbagSource::~RosbagSource() = default;
const std::string& RosbagSource::name() const {
  return impl_->bag_file;
}
const std::vector<int64_t>& RosbagSource::frameStamps() const {
  return impl_->cam0_ns;
}
const std::vector<std::string>& RosbagSource::warnings() const {
  return impl_->warnings;
}
std::unique_ptr<SequencePlayer> RosbagSource::play(const SequencePlayer::Options& options) const {
  return std::make_unique<RosbagPlayer>(*impl_, options);
}
size_t RosbagSource::cam1Count() const {
  return impl_->cam1_ns.size();
}
size_t RosbagSource::imuCount() const {
  return impl_->imu.size();
}
int RosbagSource::imageWidth() const {
  return impl_->width;
}
int RosbagSource::imageHeight() const {
  return impl_->height;
}

std::unique_ptr<SequenceSource> openSequence(const std::string& path, const std::string& calib_dir) {
  if (fs::is_directory(path)) {
    if (!calib_dir.empty())
      throw InputError(calib_dir,
                       "a calibration applies to a bag only; the folder " + path + " has its own sensor.yaml files");
    return std::make_unique<EurocFolderSource>(path);
  }
  if (!fs::exists(path)) throw InputError(path, "does not exist (expected a EuRoC folder or a ROS 1 .bag file)");
  RosbagSourceOptions o;
  if (!calib_dir.empty()) {
    const StereoCalibration c = loadCalibration(calib_dir);
    o.expected_width = c.cam0.model.width();
    o.expected_height = c.cam0.model.height();
  }
  return RosbagSource::open(path, o);
}

// ------------------------------------------------------------------- writer
BagWriteSummary writeFolderToBag(const std::string& dataset_dir, const std::string& bag_file,
                                 const RosbagTopics& topics) {
  const EurocDataset ds = EurocDataset::open(dataset_dir);
  std::vector<ImuSample> imu;
  {
    ImuCsvReader reader = ds.openImu();
    ImuSample x;
    while (reader.next(x)) imu.push_back(x);
  }
  // Everything in stamp order (IMU first at equal stamps, then cam0, cam1), like a recorder would have written it.
  struct Item {
    int64_t t_ns;
    int kind;  // 0 imu, 1 cam0, 2 cam1
    size_t index;
  };
  std::vector<Item> items;
  for (size_t k = 0; k < imu.size(); ++k) items.push_back({imu[k].t_ns, 0, k});
  for (size_t k = 0; k < ds.cam0().size(); ++k)
    if (ds.cam0()[k].exists) items.push_back({ds.cam0()[k].t_ns, 1, k});
  for (size_t k = 0; k < ds.cam1().size(); ++k)
    if (ds.cam1()[k].exists) items.push_back({ds.cam1()[k].t_ns, 2, k});
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.kind < b.kind; });
  for (const Item& it : items)
    if (it.t_ns <= 0 || it.t_ns / kSToNs > static_cast<int64_t>(UINT32_MAX))
      throw InputError(dataset_dir, stampText(it.t_ns) + " cannot be a ROS 1 time (needs 0 < t < 2^32 s)");

  const std::string part = bag_file + ".part";
  BagWriteSummary sum;
  try {
    rosbag::Bag bag;
    try {
      bag.open(part, rosbag::bagmode::Write);
    } catch (const std::exception& e) {
      throw InputError(bag_file, std::string("cannot create the bag: ") + e.what());
    }
    const int w = ds.calibration().cam0.model.width(), h = ds.calibration().cam0.model.height();
    sensor_msgs::Image img_msg;
    sensor_msgs::Imu imu_msg;
    imu_msg.orientation_covariance[0] = -1.0;  // no orientation estimate (REP 145)
    imu_msg.header.frame_id = "imu0";
    uint32_t seq[3] = {0, 0, 0};
    for (const Item& it : items) {
      ros::Time stamp;
      stamp.fromNSec(static_cast<uint64_t>(it.t_ns));
      if (it.kind == 0) {
        const ImuSample& x = imu[it.index];
        imu_msg.header.seq = seq[0]++;
        imu_msg.header.stamp = stamp;
        imu_msg.angular_velocity.x = x.gyro_radps.x();
        imu_msg.angular_velocity.y = x.gyro_radps.y();
        imu_msg.angular_velocity.z = x.gyro_radps.z();
        imu_msg.linear_acceleration.x = x.acc_mps2.x();
        imu_msg.linear_acceleration.y = x.acc_mps2.y();
        imu_msg.linear_acceleration.z = x.acc_mps2.z();
        bag.write(topics.imu, stamp, imu_msg);
        ++sum.imu;
        continue;
      }
      const ImageEntry& e = it.kind == 1 ? ds.cam0()[it.index] : ds.cam1()[it.index];
      cv::Mat img;
      try {
        img = loadMonoImage(e.path, w, h);
      } catch (const InputError& err) {
        sum.skipped.push_back(err.what());
        continue;
      }
      img_msg.header.seq = seq[it.kind]++;
      img_msg.header.stamp = stamp;
      img_msg.header.frame_id = it.kind == 1 ? "cam0" : "cam1";
      img_msg.height = static_cast<uint32_t>(img.rows);
      img_msg.width = static_cast<uint32_t>(img.cols);
      img_msg.encoding = "mono8";
      img_msg.is_bigendian = 0;
      img_msg.step = static_cast<uint32_t>(img.cols);
      img_msg.data.resize(static_cast<size_t>(img.rows) * static_cast<size_t>(img.cols));
      for (int r = 0; r < img.rows; ++r)
        std::memcpy(img_msg.data.data() + static_cast<size_t>(r) * static_cast<size_t>(img.cols), img.ptr(r),
                    static_cast<size_t>(img.cols));
      bag.write(it.kind == 1 ? topics.cam0 : topics.cam1, stamp, img_msg);
      ++(it.kind == 1 ? sum.cam0 : sum.cam1);
    }
    bag.close();
  } catch (const InputError&) {
    fs::remove(part);
    throw;
  } catch (const std::exception& e) {
    fs::remove(part);
    throw InputError(bag_file, std::string("writing the bag failed: ") + e.what());
  }
  fs::rename(part, bag_file);
  return sum;
}

}  // namespace lmsckf
