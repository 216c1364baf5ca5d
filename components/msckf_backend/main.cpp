// msckf_backend: features + IMU (+ gyro bias) in, odometry out.
// Inputs are put back into timestamp order (pipeline/ordered_inputs.h) so the
// estimator sees what lmsckf_run's pipeline gives it: raw IMU samples, then
// per frame addGyroBias(latest estimate) and addFeatures().
//   in:  /lmsckf/features, /imu0, /lmsckf/gyro_bias (when pipeline.bias_correction)
//   out: /lmsckf/odometry (nav_msgs/Odometry, camera rate, reliable +
//        transient-local so late planners get the latest pose),
//        /lmsckf/odometry_imu (IMU rate, with --imu-rate),
//        /lmsckf/frame_ack (one per processed frame: lossless replay pacing)
// Restartable: lmsckf_launch restarts it on failure (launch_cfg/*.yaml). A
// restarted process initializes from scratch through the Estimator's normal
// path, in a new world frame, which it announces: status state
// "reinitializing" until then, details `restarts` and `world_frames`, and the
// first poses flagged in their covariance (dds/world_frame.h).
// IMU gaps (a sensor stall, a vanished driver): a gap longer than
// --imu-gap-reset-s (0.5) resets the filter online (pose and world frame kept,
// window dropped, covariance re-opened: it continues); one longer than
// --imu-gap-reinit-s (2.0) starts a new Estimator (a new world frame, as after
// a restart). Counted in the status (imu_gap_resets, imu_gap_reinits).
// Calibration: from the graph unless --calib PATH / --imu-noise FILE (see feature_tracker).
// Extra flags: --calib PATH, --imu-noise FILE, --max-wait-ms N, --no-bias, --imu-rate,
//              --wait-next-imu (see feature_tracker), --imu-gap-reset-s S, --imu-gap-reinit-s S.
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
#include "dds/world_frame.h"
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
  const double gap_reset_s = std::stod(ldds::takeOption(opt.extra, "--imu-gap-reset-s", "0.5"));
  const double gap_reinit_s = std::stod(ldds::takeOption(opt.extra, "--imu-gap-reinit-s", "2.0"));
  if (!(gap_reset_s > 0.0) || !(gap_reinit_s >= gap_reset_s))
    throw lmsckf::InputError("--imu-gap-reset-s/--imu-gap-reinit-s", "need 0 < reset <= reinit");
  ldds::rejectUnknown(opt.extra);
  // The combined parameter file of lmsckf_run (launch_cfg/params/pipeline.yaml):
  // this component reads and validates its own section only.
  const lmsckf::ConfigNode root =
      opt.params_file.empty() ? lmsckf::ConfigNode() : lmsckf::ConfigNode::loadFile(opt.params_file);
  lmsckf::pipeline::PipelineConfig switches;
  lmsckf::pipeline::PipelineConfig::readSwitches(root, switches);
  const bool pipeline_bias = switches.bias_correction;
  const bool use_bias = pipeline_bias && !no_bias;
  const lmsckf::msckf::MsckfConfig msckf_config = lmsckf::msckf::MsckfConfig::fromYaml(root.child("msckf"));

  ldds::Participant participant(opt.dds);
  ldds::StatusReporter status(participant, opt);
  ldds::CalibrationSubscriber calibration_in(participant, opt, status, calib_path, imu_noise_path);
  const std::optional<lmsckf::StereoCalibration> calibration = calibration_in.wait();
  if (!calibration) {
    status.stop();
    return 0;
  }
  // Replaced by a new one (the normal initialization path) after a long IMU gap.
  auto estimator_ptr = std::make_unique<lmsckf::msckf::Estimator>(*calibration, msckf_config);
  ldds::Writer<nav_msgs::msg::Odometry> out_odom(participant, opt.topic(ldds::topic::kOdometry),
                                                 ldds::StreamQos::estimate(ldds::kOdometryHistoryDepth));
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

  const int restarts = ldds::processRestarts();
  if (restarts > 0)
    std::cerr << "msckf_backend: restarted (" << restarts
              << "): initializing again, odometry continues in a new world frame\n";
  ldds::WorldFrameAnnouncer world(restarts > 0);
  status.setDetail("world_frames", "0");
  status.setDetail("new_world_frame_poses", "0");
  if (restarts > 0) status.setDetail("message", "restarted: initializing again (a new world frame)");

  // Where every feature message that reached this process went (docs/reliability.md, "Frame accounting"):
  // messages in = frames_processed + frame_drops + frames_pending + rejected messages.
  auto reportFrameCounts = [&] {  // with m held
    status.setDetail("order_drops", std::to_string(inputs.drops()));
    status.setDetail("frame_drops", std::to_string(inputs.frameDrops()));
    status.setDetail("frames_pending", std::to_string(inputs.pendingFrames()));
    status.setDetail("transport_lost", std::to_string(rf.lost()));
    ldds::reportInputDrops(status, guard);
  };
  std::thread worker([&] {
    uint64_t forced = 0, odometry = 0, gap_resets = 0, gap_reinits = 0;
    // Frames given to the estimator: accepted (status `frames`, per estimator), before initialization, or refused.
    uint64_t frames_processed = 0, frames_uninitialized = 0, frames_rejected = 0;
    int64_t last_imu_t_ns = 0;
    int last_divergences = 0, divergences_before = 0, resets_before = 0;  // *_before: of replaced estimators
    bool last_initialized = false;
    for (;;) {
      Inputs::Event ev;
      if (!ldds::waitForEvent(inputs, m, cv, stop, ev)) return;
      if (ev.kind == Inputs::Event::Kind::kImu) {
        const double gap_s = last_imu_t_ns ? lmsckf::toSeconds(ev.imu.t_ns - last_imu_t_ns) : 0.0;
        bool gap_reset_done = false;
        last_imu_t_ns = ev.imu.t_ns;
        if (gap_s > gap_reinit_s) {
          // Blind for too long to extrapolate: initialize again, in a new world frame.
          ++gap_reinits;
          divergences_before += estimator_ptr->status().divergences;
          resets_before += estimator_ptr->status().resets;
          estimator_ptr = std::make_unique<lmsckf::msckf::Estimator>(*calibration, msckf_config);
          world.update(false);
          std::cerr << "msckf_backend: IMU gap of " << gap_s << " s at t_ns=" << ev.imu.t_ns
                    << ": initializing again (a new world frame)\n";
        } else if (gap_s > gap_reset_s && estimator_ptr->status().initialized) {
          // The pose survives the gap; velocity and the window of clones do not. The sample after the gap goes
          // in first, so that the reset sees the hole: a re-initialization in motion cannot continue the world
          // frame across it, the online reset keeps the pose.
          ++gap_resets;
          estimator_ptr->addImu(ev.imu);
          estimator_ptr->forceReset("IMU gap of " + std::to_string(gap_s) + " s");
          std::cerr << "msckf_backend: IMU gap of " << gap_s << " s at t_ns=" << ev.imu.t_ns
                    << ": online reset (pose kept)\n";
          gap_reset_done = true;
        }
        lmsckf::msckf::Estimator& estimator = *estimator_ptr;
        if (!gap_reset_done) estimator.addImu(ev.imu);
        if (out_odom_imu) {
          if (auto p = estimator.imuRatePose()) {
            if (world.flagging()) ldds::markNewWorldFrame(*p);
            out_odom_imu->write(ldds::toOdometryMsg(*p, "world", "imu0"));
          }
        }
        continue;
      }
      lmsckf::msckf::Estimator& estimator = *estimator_ptr;
      if (ev.bias) estimator.addGyroBias(*ev.bias);
      const uint64_t accepted_before = estimator.status().frames;
      auto odom = estimator.addFeatures(ev.frame);
      const auto st = estimator.status();
      ++frames_processed;
      if (st.frames == accepted_before) ++(st.initialized ? frames_rejected : frames_uninitialized);
      world.update(st.initialized);
      if (odom) {
        world.apply(*odom);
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
      // Say it when the filter diverges or (re)initializes: a user watching the log should not have to
      // poll the status topic to learn why odometry stopped.
      const int divergences = divergences_before + st.divergences;
      if (divergences != last_divergences) {
        std::cerr << "msckf_backend: divergence " << divergences << " at t_ns=" << ev.t_ns << ": " << st.last_divergence
                  << "\n";
        last_divergences = divergences;
      }
      if (st.initialized != last_initialized) {
        std::cerr << "msckf_backend: " << (st.initialized ? "initialized" : "not initialized") << " at t_ns=" << ev.t_ns
                  << " (" << st.message << ")"
                  << (st.initialized && (restarts > 0 || world.worldFrames() > 1)
                          ? ": a new world frame, its first poses are flagged in their covariance"
                          : "")
                  << "\n";
        last_initialized = st.initialized;
      }
      status.setState(st.initialized                          ? "running"
                      : st.divergences > 0 && !st.initialized ? "diverged"
                      : world.reinitializing()                ? "reinitializing"
                                                              : "initializing");
      status.setDetail("world_frames", std::to_string(world.worldFrames()));
      status.setDetail("new_world_frame_poses", std::to_string(world.flaggedPoses()));
      status.setDetail("message", st.message);
      status.setDetail("frames", std::to_string(st.frames));
      status.setDetail("odometry", std::to_string(odometry));
      status.setDetail("window", std::to_string(st.window_size));
      status.setDetail("divergences", std::to_string(divergences));
      status.setDetail("imu_gap_resets", std::to_string(gap_resets));
      status.setDetail("imu_gap_reinits", std::to_string(gap_reinits));
      status.setDetail("resets", std::to_string(resets_before + st.resets));
      status.setDetail("mean_frame_ms", std::to_string(st.mean_frame_ms));
      // t_d (camera stamp + t_d = IMU time): the odometry is stamped in IMU time, a consumer pairing it with
      // images needs it. Constant (the configured initial_s, sigma 0) unless msckf.time_offset.enabled.
      status.setDetail("time_offset_s", std::to_string(st.time_offset_s));
      status.setDetail("time_offset_sigma_s", std::to_string(st.time_offset_sigma_s));
      status.setDetail("released_by_timeout", std::to_string(forced));
      status.setDetail("frames_processed", std::to_string(frames_processed));
      status.setDetail("frames_uninitialized", std::to_string(frames_uninitialized));
      status.setDetail("frames_rejected", std::to_string(frames_rejected));
      imu_bias.reportCounts(status);
      std::lock_guard<std::mutex> lock(m);
      reportFrameCounts();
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
  {
    std::lock_guard<std::mutex> lock(m);
    reportFrameCounts();
  }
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
