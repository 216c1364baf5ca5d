#pragma once
// The IMU and (optional) gyro-bias subscriptions of the estimator-side
// components (tracker, backend). Both feed their OrderedInputs queue the same
// way — convert, push under the queue's mutex, wake the worker, count drops,
// report bad samples — so they share this wiring.
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "common/error.h"
#include "dds/component.h"
#include "dds/conversions.h"
#include "dds/endpoint.h"
#include "dds/topics.h"

namespace lmsckf::dds {

template <typename Inputs>
class ImuBiasReaders {
 public:
  using Reject = std::function<void(const std::exception&)>;

  /// `inputs`, `m`, `cv` and `status` must outlive this object.
  ImuBiasReaders(Participant& participant, const ComponentOptions& opt, bool use_bias, Inputs& inputs, std::mutex& m,
                 std::condition_variable& cv, StatusReporter& status, Reject reject)
      : imu_topic_(opt.topic(topic::kImu)),
        bias_topic_(opt.topic(topic::kGyroBias)),
        imu_(participant, imu_topic_, opt.sensorQos(400),
             [this, &inputs, &m, &cv, &status, reject](const sensor_msgs::msg::Imu& msg, const fdds::SampleInfo&) {
               try {
                 const auto s = fromImuMsg(msg, imu_topic_);
                 std::lock_guard<std::mutex> lock(m);
                 if (!inputs.pushImu(s)) status.countDrop();
                 cv.notify_one();
               } catch (const InputError& e) {
                 reject(e);
               }
             }) {
    if (!use_bias) return;
    bias_ = std::make_unique<Reader<lmsckf_msgs::msg::GyroBias>>(
        participant, bias_topic_, opt.sensorQos(400),
        [this, &inputs, &m, &cv, reject](const lmsckf_msgs::msg::GyroBias& msg, const fdds::SampleInfo&) {
          try {
            const auto b = fromGyroBiasMsg(msg, bias_topic_);
            std::lock_guard<std::mutex> lock(m);
            inputs.pushBias(b);
            cv.notify_one();
          } catch (const InputError& e) {
            reject(e);
          }
        });
  }

  /// Every reader this object made has a matched writer.
  bool matched() const { return imu_.matched() > 0 && (!bias_ || bias_->matched() > 0); }
  /// Samples received so far (status details imu_in / bias_in: a benchmark
  /// compares them with what the replay and the bias corrector published).
  uint64_t imuReceived() const { return imu_.received(); }
  uint64_t biasReceived() const { return bias_ ? bias_->received() : 0; }
  /// Sets those two counts as status details (bias_in only with a bias reader).
  void reportCounts(StatusReporter& status) const {
    status.setDetail("imu_in", std::to_string(imuReceived()));
    if (bias_) status.setDetail("bias_in", std::to_string(biasReceived()));
  }
  /// "/imu0-topic [+ bias-topic]" for start-up logs.
  std::string describe() const { return imu_topic_ + (bias_ ? " + " + bias_topic_ : std::string(" (no bias)")); }

 private:
  std::string imu_topic_;
  std::string bias_topic_;
  Reader<sensor_msgs::msg::Imu> imu_;
  std::unique_ptr<Reader<lmsckf_msgs::msg::GyroBias>> bias_;
};

}  // namespace lmsckf::dds
