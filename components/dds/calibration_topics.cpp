#include "dds/calibration_topics.h"

#include <iostream>

#include "common/error.h"
#include "dataset/calibration_source.h"
#include "dataset/kalibr_calibration.h"
#include "dds/calibration_conversions.h"
#include "dds/conversions.h"
#include "dds/input_status.h"

namespace lmsckf::dds {

StreamQos calibrationQos() {
  return {true, true, 1};
}

CalibrationPublisher::CalibrationPublisher(Participant& participant, const ComponentOptions& opt)
    : info0_(participant, opt.topic(topic::kCam0Info), calibrationQos()),
      info1_(participant, opt.topic(topic::kCam1Info), calibrationQos()),
      tf_(participant, opt.topic(topic::kTfStatic), calibrationQos()),
      noise_(participant, opt.topic(topic::kImuNoise), calibrationQos()) {}

void CalibrationPublisher::publish(const StereoCalibration& c, int64_t t_ns) {
  bool ok = info0_.write(toCameraInfoMsg(toCameraInfo(c.cam0.model, frame::kCam0), t_ns));
  ok = info1_.write(toCameraInfoMsg(toCameraInfo(c.cam1.model, frame::kCam1), t_ns)) && ok;
  ok = tf_.write(toTfMessage(calibrationTransforms(c), t_ns)) && ok;
  ok = noise_.write(toImuNoiseMsg(c.imu, frame::kImu, t_ns)) && ok;
  if (!ok) throw std::runtime_error("Fast DDS refused a calibration sample");
}

struct CalibrationSubscriber::Readers {
  std::unique_ptr<Reader<sensor_msgs::msg::CameraInfo>> info[2], info_volatile[2];
  std::unique_ptr<Reader<tf2_msgs::msg::TFMessage>> tf;
  std::unique_ptr<Reader<lmsckf_msgs::msg::ImuNoise>> noise;
};

CalibrationSubscriber::CalibrationSubscriber(Participant& participant, const ComponentOptions& opt,
                                             StatusReporter& status, const std::string& calib_path,
                                             const std::string& imu_noise_path)
    : name_(opt.name), status_(status) {
  if (!calib_path.empty()) {
    accepted_ = loadCalibration(calib_path);
    status_.setDetail("calibration", calib_path);
    return;
  }
  status_.setDetail("calibration", "graph");
  if (!imu_noise_path.empty())
    assembler_.setImuNoise(imu_noise_path == kEmbeddedEurocCalibration ? ImuCalibration()
                                                                       : loadKalibrImu(imu_noise_path));
  readers_ = std::make_unique<Readers>();
  for (int cam = 0; cam < 2; ++cam) {
    const std::string t = opt.topic(cam == 0 ? topic::kCam0Info : topic::kCam1Info);
    auto cb = [this, cam, t](const sensor_msgs::msg::CameraInfo& msg, const fdds::SampleInfo&) {
      const std::string source = messageName(t, msg.header().stamp());
      const CameraInfo info = fromCameraInfoMsg(msg);
      apply([&](CalibrationAssembler& a) { a.setCameraInfo(cam, info, source); }, source);
    };
    readers_->info[cam] = std::make_unique<Reader<sensor_msgs::msg::CameraInfo>>(participant, t, calibrationQos(), cb);
    readers_->info_volatile[cam] =
        std::make_unique<Reader<sensor_msgs::msg::CameraInfo>>(participant, t, StreamQos::sensor(false, 1), cb);
  }
  const std::string tf_topic = opt.topic(topic::kTfStatic);
  readers_->tf = std::make_unique<Reader<tf2_msgs::msg::TFMessage>>(
      participant, tf_topic, StreamQos{true, true, 10},
      [this, tf_topic](const tf2_msgs::msg::TFMessage& msg, const fdds::SampleInfo&) {
        const std::vector<FrameTransform> ts = fromTfMessage(msg, tf_topic);
        apply(
            [&](CalibrationAssembler& a) {
              for (const auto& t : ts) a.setTransform(t);
            },
            tf_topic);
      });
  if (imu_noise_path.empty()) {
    const std::string noise_topic = opt.topic(topic::kImuNoise);
    readers_->noise = std::make_unique<Reader<lmsckf_msgs::msg::ImuNoise>>(
        participant, noise_topic, calibrationQos(),
        [this, noise_topic](const lmsckf_msgs::msg::ImuNoise& msg, const fdds::SampleInfo&) {
          const std::string source = messageName(noise_topic, msg.header().stamp());
          const ImuCalibration noise = fromImuNoiseMsg(msg, source);
          apply([&](CalibrationAssembler& a) { a.setImuNoise(noise); }, source);
        });
  }
}

CalibrationSubscriber::~CalibrationSubscriber() {
  readers_.reset();
}

void CalibrationSubscriber::apply(const std::function<void(CalibrationAssembler&)>& change, const std::string& source) {
  std::lock_guard<std::mutex> lock(m_);
  if (!accepted_) {
    change(assembler_);
    status_.setDetail("calibration_missing", assembler_.missing());
    return;
  }
  CalibrationAssembler candidate = assembler_;
  change(candidate);
  const std::string diff = calibrationDifference(*accepted_, candidate.calibration());
  // The same change arrives again (both camera_info readers, a driver
  // publishing with every image): refused once.
  if (diff.empty() || diff == last_refusal_) return;
  ++refused_;
  status_.setDetail("calibration_refused", std::to_string(refused_));
  {
    std::cerr << name_ << ": calibration changed mid-run on " << source << " (" << diff
              << "): refused, keeping the calibration this component started with; restart the graph to use a new "
                 "calibration\n";
    last_refusal_ = diff;
  }
}

std::optional<StereoCalibration> CalibrationSubscriber::wait() {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (accepted_) return accepted_;
    status_.setDetail("calibration_missing", assembler_.missing());
  }
  status_.setState("waiting for calibration");
  std::cerr << name_ << ": waiting for calibration (camera_info, tf_static, imu noise)\n";
  const bool ok = waitUntilOrShutdown([&] {
    std::lock_guard<std::mutex> lock(m_);
    if (assembler_.complete()) accepted_ = assembler_.calibration();
    return accepted_.has_value();
  });
  if (!ok) return std::nullopt;
  std::lock_guard<std::mutex> lock(m_);
  status_.setDetail("calibration_missing", "");
  std::cerr << name_ << ": calibration received from the graph\n";
  return accepted_;
}

uint64_t CalibrationSubscriber::refused() const {
  std::lock_guard<std::mutex> lock(m_);
  return refused_;
}

}  // namespace lmsckf::dds
