// stereo_enhancer: raw stereo in, low-light enhanced stereo out (same stamp).
// Subscribes /cam0/image_raw + /cam1/image_raw, pairs them by stamp, runs
// lmsckf::enhance::StereoEnhancer (section `enhance` of the params file),
// publishes /cam0/image_enhanced + /cam1/image_enhanced.
#include <condition_variable>
#include <deque>
#include <iostream>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <thread>

#include "dds/cli_helpers.h"
#include "dds/component.h"
#include "dds/conversions.h"
#include "dds/input_status.h"
#include "enhance/stereo_enhancer.h"
#include "pipeline/input_guard.h"
#include "pipeline/stereo_pairer.h"

namespace {
namespace ldds = lmsckf::dds;
using lmsckf::StereoImages;
using sensor_msgs::msg::Image;

int run(int argc, char** argv) {
  ldds::blockShutdownSignals();
  cv::setNumThreads(0);  // as lmsckf_run: one core per stage process, same arithmetic
  ldds::ComponentOptions opt = ldds::ComponentOptions::parse(argc, argv, "stereo_enhancer");
  ldds::rejectUnknown(opt.extra);
  // The combined parameter file of lmsckf_run (launch_cfg/params/pipeline.yaml):
  // this component reads and validates its own section only.
  const lmsckf::ConfigNode root =
      opt.params_file.empty() ? lmsckf::ConfigNode() : lmsckf::ConfigNode::loadFile(opt.params_file);
  lmsckf::enhance::StereoEnhancer enhancer(lmsckf::enhance::EnhanceConfig::fromYaml(root.child("enhance")));

  opt.dds.shm_segment_bytes = ldds::kImageShmSegmentBytes;  // it publishes images
  ldds::Participant participant(opt.dds);
  ldds::StatusReporter status(participant, opt);
  ldds::Writer<Image> out0(participant, opt.topic(ldds::topic::kCam0Enhanced), opt.sensorQos(4));
  ldds::Writer<Image> out1(participant, opt.topic(ldds::topic::kCam1Enhanced), opt.sensorQos(4));

  std::mutex m;
  std::condition_variable cv;
  lmsckf::pipeline::StereoPairer pairer;
  lmsckf::pipeline::InputGuard guard = ldds::makeInputGuard("stereo_enhancer");  // guarded by m
  std::deque<StereoImages> queue;
  const size_t kMaxQueue = 4;  // real time: drop the oldest rather than fall behind
  uint64_t queue_drops = 0;
  bool stop = false;

  auto onImage = [&](int cam, const std::string& topic) {
    return [&, cam, topic](const Image& msg, const ldds::fdds::SampleInfo&) {
      status.countIn();
      const std::string name = ldds::messageName(topic, msg.header().stamp());
      std::lock_guard<std::mutex> lock(m);
      try {
        const int64_t t = ldds::fromTimeMsg(msg.header().stamp(), name);
        cv::Mat img = ldds::fromImageMsg(msg, name, /*allow_empty=*/cam == 1);
        if (auto pair = pairer.push(cam, t, std::move(img))) {
          // No calibration here: any size; the tracker checks it.
          if (!guard.acceptStereo(*pair, 0, 0, topic)) return;
          queue.push_back(std::move(*pair));
          while (queue.size() > kMaxQueue) {
            queue.pop_front();
            ++queue_drops;
            status.countDrop();
          }
          cv.notify_one();
        }
      } catch (const lmsckf::InputError& e) {
        guard.reject(e);
      }
    };
  };
  const std::string in0 = opt.topic(ldds::topic::kCam0Raw), in1 = opt.topic(ldds::topic::kCam1Raw);
  ldds::Reader<Image> r0(participant, in0, opt.sensorQos(4), onImage(0, in0));
  ldds::Reader<Image> r1(participant, in1, opt.sensorQos(4), onImage(1, in1));
  status.setReadyCheck(
      [&] { return r0.matched() > 0 && r1.matched() > 0 && out0.matched() > 0 && out1.matched() > 0; });
  status.setState("waiting");
  std::cerr << "stereo_enhancer: " << in0 << " + " << in1 << " -> " << out0.topicName() << " + " << out1.topicName()
            << " (domain " << opt.dds.domain_id << ")\n";

  std::thread worker([&] {
    Image msg0, msg1;
    uint64_t frames = 0;
    for (;;) {
      StereoImages in;
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return stop || !queue.empty(); });
        if (stop) return;
        in = std::move(queue.front());
        queue.pop_front();
      }
      try {
        const StereoImages out = enhancer.process(in);
        ldds::toImageMsg(out.cam0, out.t_ns, "cam0", msg0);
        out0.write(msg0);
        if (out.hasCam1()) {
          ldds::toImageMsg(out.cam1, out.t_ns, "cam1", msg1);
          out1.write(msg1);
        } else {
          out1.write(ldds::emptyImageMsg(out.t_ns, "cam1"));
        }
        status.countOut();
        ++frames;
        status.setState("running");
        const auto& st = enhancer.lastStats();
        status.setDetail("applied", st.applied == lmsckf::enhance::Mode::kBypass ? "bypass" : "enhanced");
        status.setDetail("frames", std::to_string(frames));
        status.setDetail("time_ms", std::to_string(st.time_ms));
      } catch (const lmsckf::InputError& e) {
        std::lock_guard<std::mutex> lock(m);
        guard.reject(lmsckf::InputError("frame t_ns=" + std::to_string(in.t_ns), e.what(), e.fault()));
      }
      std::lock_guard<std::mutex> lock(m);
      status.setDetail("pair_drops", std::to_string(pairer.drops()));
      status.setDetail("queue_drops", std::to_string(queue_drops));
      // Images the middleware reports lost (a reliable keep-last writer overwrote them before they were
      // delivered, or best-effort gaps): no one else can count those.
      status.setDetail("transport_lost", std::to_string(r0.lost() + r1.lost()));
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
  status.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "stereo_enhancer: " << e.what() << "\n";
    return 1;
  }
}
