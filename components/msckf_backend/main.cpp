// msckf_backend: features + IMU (+ gyro bias) in, odometry out.
// Inputs are put back into timestamp order (pipeline/ordered_inputs.h) so the
// estimator sees what lmsckf_run's pipeline gives it: raw IMU samples, then
// per frame addGyroBias(latest estimate) and addFeatures().
//   in:  /lmsckf/features, /imu0, /lmsckf/gyro_bias (when pipeline.bias_correction)
//   out: /lmsckf/odometry (nav_msgs/Odometry, camera rate, reliable +
//        transient-local so late planners get the latest pose),
//        /lmsckf/odometry_imu (IMU rate, with --imu-rate),
//        /lmsckf/frame_ack (one per processed frame: lossless replay pacing)
// Calibration: from the graph unless --calib PATH / --imu-noise FILE (see feature_tracker).
// Extra flags: --calib PATH, --imu-noise FILE, --max-wait-ms N, --no-bias, --imu-rate,
//              --wait-next-imu (see feature_tracker).
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "dds/calibration_topics.h"
#include "dds/cli_helpers.h"
#include "dds/component.h"
#include "dds/conversions.h"
#include "dds/imu_bias_readers.h"
#include "dds/input_status.h"
#include "dds/wait_for_event.h"
#include "msckf/estimator.h"
#include "pipeline/input_guard.h"
#include "pipeline/ordered_inputs.h"
#include "pipeline/pipeline_config.h"

namespace {
namespace ldds = lmsckf::dds;

int run(int argc, char** argv) {
  ldds::blockShutdownSignals();
  ldds::ComponentOptions opt = ldds::ComponentOptions::parse(argc, argv, "msckf_backend");
  const std::string calib_path = ldds::takeOption(opt.extra, "--calib", "");
  const std::string imu_noise_path = ldds::takeOption(opt.extra, "--imu-noise", "");
  const int max_wait_ms = std::stoi(ldds::takeOption(opt.extra, "--max-wait-ms", "200"));
  const bool no_bias = ldds::takeFlag(opt.extra, "--no-bias");
  const bool wait_next_imu = ldds::takeFlag(opt.extra, "--wait-next-imu");
  const bool imu_rate = ldds::takeFlag(opt.extra, "--imu-rate");
  ldds::rejectUnknown(opt.extra);
  // The combined parameter file of lmsckf_run (launch_cfg/params/pipeline.yaml):
  // this component reads and validates its own section only.
  const lmsckf::ConfigNode root =
      opt.params_file.empty() ? lmsckf::ConfigNode() : lmsckf::ConfigNode::loadFile(opt.params_file);
  lmsckf::pipeline::PipelineConfig switches;
  lmsckf::pipeline::PipelineConfig::readSwitches(root, switches);
  const bool pipeline_bias = switches.bias_correction;
  const bool use_bias = pipeline_bias && !no_bias;
  const auto config = lmsckf::msckf::MsckfConfig::fromYaml(root.child("msckf"));

  ldds::Participant participant(opt.dds);
  ldds::StatusReporter status(participant, opt);
  ldds::CalibrationSubscriber calibration_in(participant, opt, status, calib_path, imu_noise_path);
  const std::optional<lmsckf::StereoCalibration> calibration = calibration_in.wait();
  if (!calibration) {
    status.stop();
    return 0;
  }
  lmsckf::msckf::Estimator estimator(*calibration, config);
  ldds::Writer<nav_msgs::msg::Odometry> out_odom(participant, opt.topic(ldds::topic::kOdometry),
                                                 ldds::StreamQos::estimate(10));
  std::unique_ptr<ldds::Writer<nav_msgs::msg::Odometry>> out_odom_imu;
  if (imu_rate)
    out_odom_imu = std::make_unique<ldds::Writer<nav_msgs::msg::Odometry>>(
        participant, opt.topic(ldds::topic::kOdometry + "_imu"), ldds::StreamQos::sensor(false, 10));
  ldds::Writer<lmsckf_msgs::msg::FrameAck> out_ack(participant, opt.topic(ldds::topic::kFrameAck),
                                                   ldds::StreamQos::sensor(true, 50));

  using Inputs = lmsckf::pipeline::OrderedInputs<lmsckf::FeatureFrame>;
  Inputs::Options io;
  io.wait_for_bias = use_bias;
  io.max_wait = std::chrono::milliseconds(max_wait_ms);
  io.wait_for_next_imu = wait_next_imu;
  std::mutex m;
  std::condition_variable cv;
  Inputs inputs(io);
  lmsckf::pipeline::InputGuard guard = ldds::makeInputGuard("msckf_backend");  // guarded by m, as inputs
  bool stop = false;
  const std::string feat_topic = opt.topic(ldds::topic::kFeatures);
  ldds::Reader<lmsckf_msgs::msg::TrackedFeatures> rf(
      participant, feat_topic, opt.sensorQos(20),
      [&](const lmsckf_msgs::msg::TrackedFeatures& msg, const ldds::fdds::SampleInfo&) {
        status.countIn();
        const std::string name = ldds::messageName(feat_topic, msg.header().stamp());
        std::lock_guard<std::mutex> lock(m);
        try {
          lmsckf::FeatureFrame f = ldds::fromFeaturesMsg(msg, name);
          const int64_t t = f.t_ns;
          if (!inputs.pushFrame(t, std::move(f))) status.countDrop();
          cv.notify_one();
        } catch (const lmsckf::InputError& e) {
          guard.reject(e);
        }
      });
  ldds::ImuBiasReaders<Inputs> imu_bias(participant, opt, use_bias, inputs, guard, m, cv, status);
  status.setReadyCheck([&] { return rf.matched() > 0 && imu_bias.matched(); });
  status.setState("waiting");
  std::cerr << "msckf_backend: " << feat_topic << " + " << imu_bias.describe() << " -> " << out_odom.topicName()
            << " (domain " << opt.dds.domain_id << ")\n";

  std::thread worker([&] {
    uint64_t forced = 0, odometry = 0;
    int last_divergences = 0;
    bool last_initialized = false;
    for (;;) {
      Inputs::Event ev;
      if (!ldds::waitForEvent(inputs, m, cv, stop, ev)) return;
      if (ev.kind == Inputs::Event::Kind::kImu) {
        estimator.addImu(ev.imu);
        if (out_odom_imu) {
          if (auto p = estimator.imuRatePose()) out_odom_imu->write(ldds::toOdometryMsg(*p, "world", "imu0"));
        }
        continue;
      }
      if (ev.bias) estimator.addGyroBias(*ev.bias);
      const auto odom = estimator.addFeatures(ev.frame);
      if (odom) {
        out_odom.write(ldds::toOdometryMsg(*odom, "world", "imu0"));
        ++odometry;
        status.countOut();
      }
      lmsckf_msgs::msg::FrameAck ack;
      std_msgs::msg::Header h;
      h.stamp(ldds::toTimeMsg(ev.t_ns));
      h.frame_id("");
      ack.header(h);
      ack.name(opt.name);
      out_ack.write(ack);
      forced += ev.forced ? 1 : 0;
      const auto st = estimator.status();
      // Say it when the filter diverges or (re)initializes: a user watching the log should not have to
      // poll the status topic to learn why odometry stopped.
      if (st.divergences != last_divergences) {
        std::cerr << "msckf_backend: divergence " << st.divergences << " at t_ns=" << ev.t_ns << ": "
                  << st.last_divergence << "\n";
        last_divergences = st.divergences;
      }
      if (st.initialized != last_initialized) {
        std::cerr << "msckf_backend: " << (st.initialized ? "initialized" : "not initialized") << " at t_ns=" << ev.t_ns
                  << " (" << st.message << ")\n";
        last_initialized = st.initialized;
      }
      status.setState(st.divergences > 0 && !st.initialized ? "diverged" : st.initialized ? "running" : "initializing");
      status.setDetail("message", st.message);
      status.setDetail("frames", std::to_string(st.frames));
      status.setDetail("odometry", std::to_string(odometry));
      status.setDetail("window", std::to_string(st.window_size));
      status.setDetail("divergences", std::to_string(st.divergences));
      status.setDetail("resets", std::to_string(st.resets));
      status.setDetail("mean_frame_ms", std::to_string(st.mean_frame_ms));
      status.setDetail("released_by_timeout", std::to_string(forced));
      imu_bias.reportCounts(status);
      std::lock_guard<std::mutex> lock(m);
      status.setDetail("order_drops", std::to_string(inputs.drops()));
      ldds::reportInputDrops(status, guard);
    }
  });
  ldds::waitForShutdown();
  {
    std::lock_guard<std::mutex> lock(m);
    stop = true;
  }
  cv.notify_all();
  worker.join();
  // Final totals for the last (alive=false) status.
  imu_bias.reportCounts(status);
  ldds::reportInputDrops(status, guard);
  // Late planners and the listener must get everything that was published.
  out_odom.waitForAcknowledgments(std::chrono::milliseconds(500));
  status.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "msckf_backend: " << e.what() << "\n";
    return 1;
  }
}
