#pragma once
// The IMU and (optional) gyro-bias subscriptions of the estimator-side
// components (tracker, backend). Both feed their OrderedInputs queue the same
// way - convert, check under the input policy, push under the queue's mutex,
// wake the worker - so they share this wiring.
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>

#include "common/error.h"
#include "dds/component.h"
#include "dds/conversions.h"
#include "dds/endpoint.h"
#include "dds/input_status.h"
#include "dds/topics.h"
#include "pipeline/input_guard.h"

namespace lmsckf::dds {

template <typename Inputs>
class ImuBiasReaders {
 public:
  /// `inputs`, `guard`, `m`, `cv` and `status` must outlive this object; `m`
  /// guards `inputs` and `guard`. A bad sample or estimate goes to `guard`
  /// (dropped, counted, logged); one not after the previous is a drop too.
  ImuBiasReaders(Participant& participant, const ComponentOptions& opt, bool use_bias, Inputs& inputs,
                 pipeline::InputGuard& guard, std::mutex& m, std::condition_variable& cv, StatusReporter& status)
      : imu_topic_(opt.topic(topic::kImu)),
        bias_topic_(opt.topic(topic::kGyroBias)),
        imu_(participant, imu_topic_, opt.sensorQos(400),
             [this, &inputs, &guard, &m, &cv, &status](const sensor_msgs::msg::Imu& msg, const fdds::SampleInfo&) {
               const std::string name = messageName(imu_topic_, msg.header().stamp());
               std::lock_guard<std::mutex> lock(m);
               try {
                 const ImuSample s = fromImuMsg(msg, name);
                 if (!guard.acceptImu(s, imu_topic_)) return;
                 if (!inputs.pushImu(s)) status.countDrop();
                 cv.notify_one();
               } catch (const InputError& e) {
                 guard.reject(e);
               }
             }) {
    if (!use_bias) return;
    bias_ = std::make_unique<Reader<lmsckf_msgs::msg::GyroBias>>(
        participant, bias_topic_, opt.sensorQos(400),
        [this, &inputs, &guard, &m, &cv](const lmsckf_msgs::msg::GyroBias& msg, const fdds::SampleInfo&) {
          const std::string name = messageName(bias_topic_, msg.header().stamp());
          std::lock_guard<std::mutex> lock(m);
          try {
            inputs.pushBias(fromGyroBiasMsg(msg, name));
            cv.notify_one();
          } catch (const InputError& e) {
            guard.reject(e);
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
