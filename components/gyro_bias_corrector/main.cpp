// gyro_bias_corrector: IMU in; per accepted sample the bias estimate
// (/lmsckf/gyro_bias, stamped like the estimate) and the bias-compensated
// sample (/imu0/compensated). Runs lmsckf::bias::GyroBiasCorrector (section
// `gyro_bias` of the params file) in the listener callback: it costs
// microseconds per sample and IMU arrives as one ordered stream.
// Extra flags: --calib PATH (IMU noise from a calibration file instead of the
// graph's /imu0/noise), --imu-noise FILE (a Kalibr imu.yaml or "euroc"
// instead of /imu0/noise); see dds/calibration_topics.h.
#include <iostream>
#include <mutex>
#include <optional>

#include "bias/gyro_bias_corrector.h"
#include "dds/calibration_topics.h"
#include "dds/cli_helpers.h"
#include "dds/component.h"
#include "dds/conversions.h"
#include "dds/input_status.h"
#include "pipeline/input_guard.h"

namespace {
namespace ldds = lmsckf::dds;

int run(int argc, char** argv) {
  ldds::blockShutdownSignals();
  ldds::ComponentOptions opt = ldds::ComponentOptions::parse(argc, argv, "gyro_bias_corrector");
  const std::string calib_path = ldds::takeOption(opt.extra, "--calib", "");
  const std::string imu_noise_path = ldds::takeOption(opt.extra, "--imu-noise", "");
  ldds::rejectUnknown(opt.extra);
  // The combined parameter file of lmsckf_run (launch_cfg/params/pipeline.yaml):
  // this component reads and validates its own section only.
  const lmsckf::ConfigNode root =
      opt.params_file.empty() ? lmsckf::ConfigNode() : lmsckf::ConfigNode::loadFile(opt.params_file);
  const auto config = lmsckf::bias::GyroBiasConfig::fromYaml(root.child("gyro_bias"));

  ldds::Participant participant(opt.dds);
  ldds::StatusReporter status(participant, opt);
  ldds::CalibrationSubscriber calibration_in(participant, opt, status, calib_path, imu_noise_path);
  const std::optional<lmsckf::StereoCalibration> calibration = calibration_in.wait();
  if (!calibration) {
    status.stop();
    return 0;
  }
  lmsckf::bias::GyroBiasCorrector corrector(config, calibration->imu);
  ldds::Writer<lmsckf_msgs::msg::GyroBias> out_bias(participant, opt.topic(ldds::topic::kGyroBias), opt.sensorQos(400));
  ldds::Writer<sensor_msgs::msg::Imu> out_imu(participant, opt.topic(ldds::topic::kImuCompensated), opt.sensorQos(400));
  std::mutex m;
  // The same policy as the tracker and the backend: they drop the same samples.
  lmsckf::pipeline::InputGuard guard = ldds::makeInputGuard("gyro_bias_corrector");
  uint64_t dropped = 0, tick = 0;
  bool warned_stamp = false;
  const std::string imu_topic = opt.topic(ldds::topic::kImu);
  ldds::Reader<sensor_msgs::msg::Imu> reader(
      participant, imu_topic, opt.sensorQos(400), [&](const sensor_msgs::msg::Imu& msg, const ldds::fdds::SampleInfo&) {
        status.countIn();
        std::lock_guard<std::mutex> lock(m);
        lmsckf::ImuSample s;
        try {
          s = ldds::fromImuMsg(msg, ldds::messageName(imu_topic, msg.header().stamp()));
        } catch (const lmsckf::InputError& e) {
          guard.reject(e);
          ldds::reportInputDrops(status, guard);
          return;
        }
        if (!guard.acceptImu(s, imu_topic)) {
          ldds::reportInputDrops(status, guard);
          return;
        }
        const auto r = corrector.addImu(s);
        if (r == lmsckf::bias::SampleResult::kDroppedOutOfOrder || r == lmsckf::bias::SampleResult::kDroppedNonFinite) {
          ++dropped;
          status.countDrop();
          std::cerr << "gyro_bias_corrector: " << corrector.lastWarning() << "\n";
          return;
        }
        // The estimate is the one after this sample; stamp it so (consumers
        // wait for the estimate of the last sample before each frame).
        lmsckf::GyroBiasEstimate e = corrector.estimate();
        if (e.t_ns != s.t_ns) {
          if (!warned_stamp)
            std::cerr << "gyro_bias_corrector: estimate stamp " << e.t_ns << " != sample stamp " << s.t_ns
                      << ": using the sample's\n";
          warned_stamp = true;
          e.t_ns = s.t_ns;
        }
        out_bias.write(ldds::toGyroBiasMsg(e, "imu0"));
        out_imu.write(ldds::toImuMsg(corrector.compensate(s), "imu0"));
        status.countOut();
        status.setState(!corrector.initialized()     ? "initializing"
                        : corrector.estimate().valid ? "valid"
                                                     : "converging");
        if (tick++ % 200 == 0) {
          const auto& b = corrector.estimate().bias_radps;
          status.setDetail("bias_radps",
                           std::to_string(b.x()) + " " + std::to_string(b.y()) + " " + std::to_string(b.z()));
          status.setDetail("static_duty", std::to_string(corrector.counters().staticDutyCycle()));
          status.setDetail("dropped", std::to_string(dropped));
        }
      });
  status.setReadyCheck([&] { return reader.matched() > 0 && out_bias.matched() > 0; });
  status.setState("waiting");
  std::cerr << "gyro_bias_corrector: " << imu_topic << " -> " << out_bias.topicName() << " + " << out_imu.topicName()
            << " (domain " << opt.dds.domain_id << ")\n";
  ldds::waitForShutdown();
  status.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "gyro_bias_corrector: " << e.what() << "\n";
    return 1;
  }
}
