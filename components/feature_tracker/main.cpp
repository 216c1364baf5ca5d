// feature_tracker: stereo images + IMU (+ gyro bias) in, tracked features out.
// Inputs are put back into timestamp order (pipeline/ordered_inputs.h) so the
// tracker sees exactly what lmsckf_run's pipeline gives it: raw IMU samples,
// then per frame setGyroBias(latest estimate) and track().
//   images: /cam{0,1}/image_enhanced, or /cam{0,1}/image_raw when the params
//           file says pipeline.enhance: false (or remap them)
//   IMU:    /imu0 (raw; the tracker subtracts the bias it is given)
//   bias:   /lmsckf/gyro_bias when pipeline.bias_correction (--no-bias: ignore)
//   out:    /lmsckf/features
// Calibration: from the graph (/cam{0,1}/camera_info, /tf_static, /imu0/noise;
// dds/calibration_topics.h) unless --calib PATH (a EuRoC folder, Kalibr
// camchain-imucam.yaml, lmsckf calibration YAML or "euroc") or --imu-noise FILE.
// Extra flags: --calib PATH, --imu-noise FILE,
//              --max-wait-ms N (release a frame without the IMU sample at its
//              stamp after N ms), --no-bias, --wait-next-imu (the earlier,
//              slower release rule: wait for a sample past the frame).
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <optional>
#include <thread>

#include "dds/calibration_topics.h"
#include "dds/cli_helpers.h"
#include "dds/component.h"
#include "dds/conversions.h"
#include "dds/feature_ids.h"
#include "dds/imu_bias_readers.h"
#include "dds/input_status.h"
#include "dds/wait_for_event.h"
#include "pipeline/input_guard.h"
#include "pipeline/ordered_inputs.h"
#include "pipeline/pipeline_config.h"
#include "pipeline/stereo_pairer.h"
#include "track/stereo_tracker.h"

namespace {
namespace ldds = lmsckf::dds;
using lmsckf::StereoImages;

int run(int argc, char** argv) {
  ldds::blockShutdownSignals();
  cv::setNumThreads(0);  // as lmsckf_run: one core per stage process, same arithmetic
  ldds::ComponentOptions opt = ldds::ComponentOptions::parse(argc, argv, "feature_tracker");
  const std::string calib_path = ldds::takeOption(opt.extra, "--calib", "");
  const std::string imu_noise_path = ldds::takeOption(opt.extra, "--imu-noise", "");
  const int max_wait_ms = std::stoi(ldds::takeOption(opt.extra, "--max-wait-ms", "200"));
  const bool no_bias = ldds::takeFlag(opt.extra, "--no-bias");
  const bool wait_next_imu = ldds::takeFlag(opt.extra, "--wait-next-imu");
  ldds::rejectUnknown(opt.extra);
  // The combined parameter file of lmsckf_run (launch_cfg/params/pipeline.yaml):
  // this component reads and validates its own section only.
  const lmsckf::ConfigNode root =
      opt.params_file.empty() ? lmsckf::ConfigNode() : lmsckf::ConfigNode::loadFile(opt.params_file);
  lmsckf::pipeline::PipelineConfig switches;
  lmsckf::pipeline::PipelineConfig::readSwitches(root, switches);
  const bool pipeline_enhance = switches.enhance, pipeline_bias = switches.bias_correction;
  const bool use_bias = pipeline_bias && !no_bias;
  const auto config = lmsckf::track::TrackerConfig::fromYaml(root.child("tracker"));

  ldds::Participant participant(opt.dds);
  ldds::StatusReporter status(participant, opt);
  ldds::CalibrationSubscriber calibration_in(participant, opt, status, calib_path, imu_noise_path);
  const std::optional<lmsckf::StereoCalibration> calibration = calibration_in.wait();
  if (!calibration) {
    status.stop();
    return 0;
  }
  const int width = calibration->cam0.model.width(), height = calibration->cam0.model.height();
  lmsckf::track::StereoTracker tracker(*calibration, config);
  ldds::Writer<lmsckf_msgs::msg::TrackedFeatures> out(participant, opt.topic(ldds::topic::kFeatures),
                                                      opt.sensorQos(20));

  using Inputs = lmsckf::pipeline::OrderedInputs<StereoImages>;
  Inputs::Options io;
  io.wait_for_bias = use_bias;
  io.max_wait = std::chrono::milliseconds(max_wait_ms);
  io.wait_for_next_imu = wait_next_imu;
  std::mutex m;
  std::condition_variable cv;
  Inputs inputs(io);
  lmsckf::pipeline::StereoPairer pairer;
  lmsckf::pipeline::InputGuard guard = ldds::makeInputGuard("feature_tracker");  // guarded by m, as inputs
  bool stop = false;

  auto onImage = [&](int cam, const std::string& topic) {
    return [&, cam, topic](const sensor_msgs::msg::Image& msg, const ldds::fdds::SampleInfo&) {
      status.countIn();
      const std::string name = ldds::messageName(topic, msg.header().stamp());
      std::lock_guard<std::mutex> lock(m);
      try {
        const int64_t t = ldds::fromTimeMsg(msg.header().stamp(), name);
        cv::Mat img = ldds::fromImageMsg(msg, name, cam == 1);
        if (auto pair = pairer.push(cam, t, std::move(img))) {
          if (!guard.acceptStereo(*pair, width, height, topic)) return;
          if (!inputs.pushFrame(pair->t_ns, std::move(*pair))) status.countDrop();
          cv.notify_one();
        }
      } catch (const lmsckf::InputError& e) {
        guard.reject(e);
      }
    };
  };
  const std::string img0 = opt.topic(pipeline_enhance ? ldds::topic::kCam0Enhanced : ldds::topic::kCam0Raw);
  const std::string img1 = opt.topic(pipeline_enhance ? ldds::topic::kCam1Enhanced : ldds::topic::kCam1Raw);
  ldds::Reader<sensor_msgs::msg::Image> r0(participant, img0, opt.sensorQos(8), onImage(0, img0));
  ldds::Reader<sensor_msgs::msg::Image> r1(participant, img1, opt.sensorQos(8), onImage(1, img1));
  ldds::ImuBiasReaders<Inputs> imu_bias(participant, opt, use_bias, inputs, guard, m, cv, status);
  status.setReadyCheck([&] { return r0.matched() > 0 && r1.matched() > 0 && imu_bias.matched() && out.matched() > 0; });
  status.setState("waiting");
  std::cerr << "feature_tracker: " << img0 << " + " << img1 << " + " << imu_bias.describe() << " -> " << out.topicName()
            << " (domain " << opt.dds.domain_id << ")\n";

  const uint64_t id_offset = ldds::featureIdOffset(ldds::processRestarts());
  status.setDetail("feature_id_offset", std::to_string(id_offset));
  if (id_offset > 0)
    std::cerr << "feature_tracker: restarted (" << ldds::processRestarts() << "): feature ids offset by " << id_offset
              << "\n";
  // Where every image that reached this process went (docs/reliability.md, "Frame accounting"):
  // images in = 2 x (frames tracked + frame_drops + frames_pending) + pair_drops + rejected images.
  auto reportFrameCounts = [&] {  // with m held
    status.setDetail("order_drops", std::to_string(inputs.drops() + pairer.drops()));
    status.setDetail("pair_drops", std::to_string(pairer.drops()));
    status.setDetail("frame_drops", std::to_string(inputs.frameDrops()));
    status.setDetail("frames_pending", std::to_string(inputs.pendingFrames()));
    status.setDetail("transport_lost", std::to_string(r0.lost() + r1.lost()));
    ldds::reportInputDrops(status, guard);
  };
  std::thread worker([&] {
    uint64_t frames = 0, forced = 0;
    for (;;) {
      Inputs::Event ev;
      if (!ldds::waitForEvent(inputs, m, cv, stop, ev)) return;
      if (ev.kind == Inputs::Event::Kind::kImu) {
        tracker.addImu(ev.imu);
        continue;
      }
      try {
        if (ev.bias) tracker.setGyroBias(*ev.bias);
        lmsckf::FeatureFrame f = tracker.track(ev.frame);
        for (auto& feature : f.features) feature.id += id_offset;
        out.write(ldds::toFeaturesMsg(f, "cam0"));
        status.countOut();
        ++frames;
        forced += ev.forced ? 1 : 0;
        status.setState("running");
        const auto& st = tracker.lastStats();
        status.setDetail("frames", std::to_string(frames));
        status.setDetail("features", std::to_string(f.features.size()));
        status.setDetail("prior_used", st.prior_used ? "yes" : "no");
        status.setDetail("released_by_timeout", std::to_string(forced));
      } catch (const lmsckf::InputError& e) {
        std::lock_guard<std::mutex> lock(m);
        guard.reject(lmsckf::InputError("frame t_ns=" + std::to_string(ev.t_ns), e.what(), e.fault()));
      }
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
  status.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "feature_tracker: " << e.what() << "\n";
    return 1;
  }
}
