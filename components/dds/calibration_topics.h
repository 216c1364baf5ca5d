#pragma once
// The calibration on the graph, as ROS 2 carries it:
//   /cam0/camera_info, /cam1/camera_info  sensor_msgs/msg/CameraInfo
//   /tf_static                            tf2_msgs/msg/TFMessage: imu0->cam0, imu0->cam1, base_link->imu0
//   /imu0/noise                           lmsckf_msgs/msg/ImuNoise (no ROS 2 message has it)
// all reliable + transient local, as static_transform_publisher does, so a
// component that starts after the publisher still receives them. Frames and
// the transport-free assembly: dataset/calibration_assembler.h.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dataset/calibration.h"
#include "dataset/calibration_assembler.h"
#include "dds/component.h"
#include "dds/endpoint.h"

namespace lmsckf::dds {

/// The QoS of the four calibration writers (reliable, transient local, depth 1).
StreamQos calibrationQos();

/// Publishes a calibration once; the writers keep it for late joiners for
/// as long as this object lives (the replay, a driver).
class CalibrationPublisher {
 public:
  CalibrationPublisher(Participant& participant, const ComponentOptions& options);
  void publish(const StereoCalibration& calib, int64_t t_ns);

 private:
  Writer<sensor_msgs::msg::CameraInfo> info0_, info1_;
  Writer<tf2_msgs::msg::TFMessage> tf_;
  Writer<lmsckf_msgs::msg::ImuNoise> noise_;
};

/// A component's calibration. With `calib_path` (--calib: anything
/// dataset/calibration_source.h loads) it is that file's and nothing is
/// subscribed. Otherwise it comes from the topics above; `imu_noise_path`
/// (--imu-noise: a Kalibr imu.yaml, or "euroc") then replaces /imu0/noise for
/// drivers that do not publish it. camera_info is read with two readers, one
/// transient local (this graph's publisher, late joining) and one volatile
/// best-effort (a ROS 2 camera driver publishing it with every image).
/// Once taken, the calibration is fixed: a different one arriving later is
/// refused - logged and counted (status detail calibration_refused) once per
/// distinct change - and the component keeps the one it started with.
class CalibrationSubscriber {
 public:
  CalibrationSubscriber(Participant& participant, const ComponentOptions& options, StatusReporter& status,
                        const std::string& calib_path, const std::string& imu_noise_path);
  ~CalibrationSubscriber();
  CalibrationSubscriber(const CalibrationSubscriber&) = delete;
  CalibrationSubscriber& operator=(const CalibrationSubscriber&) = delete;

  /// Status "waiting for calibration" (detail calibration_missing) until the
  /// calibration is complete; nullopt when a shutdown came first.
  std::optional<StereoCalibration> wait();
  uint64_t refused() const;

 private:
  struct Readers;
  void apply(const std::function<void(CalibrationAssembler&)>& change, const std::string& source);

  std::string name_;
  StatusReporter& status_;
  mutable std::mutex m_;
  CalibrationAssembler assembler_;
  std::optional<StereoCalibration> accepted_;
  uint64_t refused_ = 0;
  std::string last_refusal_;
  std::unique_ptr<Readers> readers_;  // last: destroyed first, stops the callbacks
};

}  // namespace lmsckf::dds
