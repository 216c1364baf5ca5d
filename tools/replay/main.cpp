// lmsckf_replay: publishes a EuRoC-layout folder or a ROS 1 bag as EuRoC
// ships it (/cam0/image_raw, /cam1/image_raw, /imu0) on ROS 2-style topics
// (rt/cam0/image_raw, rt/cam1/image_raw, rt/imu0; rename with --remap), and
// its calibration once, transient local, as a camera driver and
// static_transform_publisher would (/cam0/camera_info, /cam1/camera_info,
// /tf_static, /imu0/noise: dds/calibration_topics.h).
//
//   lmsckf_replay --dataset DIR|FILE.bag [--calib PATH] [--rate realtime|lossless|<k>x] [--start S]
//                 [--duration S] [--loop N] [--wait-for NAMES] [--ack-timeout-ms N]
//                 [--no-progress] [--inject FAULTS [--seed N]]
//                 [common DDS flags: --domain --transport --remap ...]
//
// Rate control:
//   realtime  stamps paced at wall-clock speed (default)
//   <k>x      k times real time (e.g. 2x, 0.5x)
//   lossless  paced by the graph: after each frame (and the one IMU sample
//             past it, which the consumers need to release the frame) wait
//             for the backend's /lmsckf/frame_ack; a slow machine changes the
//             timing, never the result. Everything is reliable.
// Before publishing, waits until the components named by --wait-for
// (comma-separated; lossless default: msckf_backend) report "ready" on
// /lmsckf/status, i.e. their whole data path is matched.
// A missing right image is sent as a 0x0 mono8 image (see dds/stereo_pairer.h).
// A bag is checked whole before anything is published (dataset_bag/rosbag_source.h).
// A folder has its calibration (sensor.yaml files); a bag carries none, so it
// needs --calib (a EuRoC folder, a Kalibr camchain-imucam.yaml + imu.yaml, an
// lmsckf calibration YAML or "euroc": dataset/calibration_source.h), and its
// image size is checked against that calibration.
// --inject puts faults into the published streams (fault_injection.h: dropped
// images, IMU gaps, duplicates, swaps, NaN/Inf, corrupt images, a burst); what
// was injected is in the status details injected_<kind> and the summary.
// The replay's own status carries the pacing clock (clock_t0_ns,
// clock_steady0_ns = CLOCK_MONOTONIC at the schedule's start, speed) so
// lmsckf_odom_listener can measure latency from the scheduled image
// publication on the same host.
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "dataset/calibration_source.h"
#include "dataset/sequence_source.h"
#include "dataset_bag/rosbag_source.h"
#include "dds/calibration_topics.h"
#include "dds/cli_helpers.h"
#include "dds/component.h"
#include "dds/conversions.h"
#include "dds/input_status.h"
#include "fault_injection.h"
#include "pipeline/input_guard.h"

namespace {
namespace ldds = lmsckf::dds;
using Clock = std::chrono::steady_clock;

std::set<std::string> splitNames(const std::string& s) {
  std::set<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.insert(item);
  return out;
}

double parseSeconds(const std::string& flag, const std::string& v) {
  try {
    size_t pos = 0;
    const double x = std::stod(v, &pos);
    if (pos != v.size() || !(x >= 0.0)) throw std::invalid_argument(v);
    return x;
  } catch (const std::exception&) {
    throw lmsckf::InputError(flag, "expected seconds >= 0, got '" + v + "'");
  }
}

int run(int argc, char** argv) {
  ldds::blockShutdownSignals();
  ldds::ComponentOptions opt = ldds::ComponentOptions::parse(argc, argv, "replay");
  // The replay ends the graph and is not restarted: of a stalled handshake
  // with it, the other side (waiting for its data) gives up and restarts.
  opt.dds.handshake_stall_s = 0.0;
  opt.dds.shm_segment_bytes = ldds::kImageShmSegmentBytes;  // it publishes images
  const std::string dataset_dir = ldds::takeOption(opt.extra, "--dataset", "");
  const std::string calib_dir = ldds::takeOption(opt.extra, "--calib", "");
  const std::string rate = ldds::takeOption(opt.extra, "--rate", "realtime");
  const double start_s = parseSeconds("--start", ldds::takeOption(opt.extra, "--start", "0"));
  const double duration_s = parseSeconds("--duration", ldds::takeOption(opt.extra, "--duration", "0"));
  const int loops = std::stoi(ldds::takeOption(opt.extra, "--loop", "1"));
  const int ack_timeout_ms = std::stoi(ldds::takeOption(opt.extra, "--ack-timeout-ms", "5000"));
  const bool progress = !ldds::takeFlag(opt.extra, "--no-progress");
  const std::string inject = ldds::takeOption(opt.extra, "--inject", "");
  const uint64_t seed = std::stoull(ldds::takeOption(opt.extra, "--seed", "1"));
  const bool lossless = rate == "lossless";
  const std::set<std::string> wait_for =
      splitNames(ldds::takeOption(opt.extra, "--wait-for", lossless ? "msckf_backend" : ""));
  ldds::rejectUnknown(opt.extra);
  if (dataset_dir.empty()) throw lmsckf::InputError("--dataset", "is required (a EuRoC-layout folder or a ROS 1 .bag)");
  if (loops < 1) throw lmsckf::InputError("--loop", "must be >= 1");
  double speed = 1.0;
  if (!lossless && rate != "realtime") {
    if (rate.size() < 2 || rate.back() != 'x')
      throw lmsckf::InputError("--rate", "expected realtime, lossless or <k>x");
    speed = std::atof(rate.substr(0, rate.size() - 1).c_str());
    if (!(speed > 0.0)) throw lmsckf::InputError("--rate", "speed factor must be > 0, got '" + rate + "'");
  }
  if (lossless) opt.best_effort = false;
  lmsckf::replay::FaultInjector faults(inject, seed);

  const bool is_folder = std::filesystem::is_directory(dataset_dir);
  if (!is_folder && std::filesystem::exists(dataset_dir) && calib_dir.empty())
    throw lmsckf::InputError(dataset_dir,
                             "a bag carries no calibration: pass --calib (a EuRoC folder, a Kalibr "
                             "camchain-imucam.yaml, an lmsckf calibration YAML, or 'euroc')");
  const std::unique_ptr<lmsckf::SequenceSource> source = lmsckf::openSequence(dataset_dir, calib_dir);
  const lmsckf::StereoCalibration calibration =
      is_folder ? lmsckf::loadStereoCalibration(dataset_dir) : lmsckf::loadCalibration(calib_dir);
  for (const auto& w : source->warnings()) std::cerr << "replay: warning: " << w << "\n";
  const std::vector<int64_t>& frame_stamps_ns = source->frameStamps();
  if (frame_stamps_ns.empty()) throw lmsckf::InputError(dataset_dir, "no stereo frames");
  const int64_t first_ns = frame_stamps_ns.front();
  const int64_t span_ns = frame_stamps_ns.back() - first_ns;
  faults.setOrigin(first_ns);
  lmsckf::SequencePlayer::Options po;
  po.start_ns = first_ns + lmsckf::toNanoseconds(start_s);
  po.end_ns = duration_s > 0.0 ? po.start_ns + lmsckf::toNanoseconds(duration_s) : INT64_MAX;

  ldds::Participant participant(opt.dds);
  ldds::Writer<sensor_msgs::msg::Image> cam0(participant, opt.topic(ldds::topic::kCam0Raw), opt.sensorQos(4));
  ldds::Writer<sensor_msgs::msg::Image> cam1(participant, opt.topic(ldds::topic::kCam1Raw), opt.sensorQos(4));
  ldds::Writer<sensor_msgs::msg::Imu> imu(participant, opt.topic(ldds::topic::kImu), opt.sensorQos(400));
  ldds::StatusReporter status(participant, opt);
  // Before waiting for the graph: the components become ready only once they have it.
  ldds::CalibrationPublisher calibration_out(participant, opt);
  calibration_out.publish(calibration, first_ns);

  std::mutex m;
  std::condition_variable cv;
  int64_t acked_t_ns = INT64_MIN;
  std::map<std::string, std::string> states;
  ldds::Reader<lmsckf_msgs::msg::FrameAck> acks(
      participant, opt.topic(ldds::topic::kFrameAck), ldds::StreamQos::sensor(true, 50),
      [&](const lmsckf_msgs::msg::FrameAck& a, const ldds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(m);
        acked_t_ns = std::max(acked_t_ns, ldds::fromTimeMsg(a.header().stamp()));
        cv.notify_all();
      });
  ldds::Reader<lmsckf_msgs::msg::ComponentStatus> statuses(
      participant, opt.topic(ldds::topic::kStatus), ldds::StreamQos::estimate(1),
      [&](const lmsckf_msgs::msg::ComponentStatus& s, const ldds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(m);
        states[s.name()] = s.alive() ? s.state() : "stopped";
        cv.notify_all();
      });
  status.setState("waiting for graph");
  if (!wait_for.empty()) {
    std::cerr << "replay: waiting for components to be ready:";
    for (const auto& n : wait_for) std::cerr << " " << n;
    std::cerr << "\n";
    std::unique_lock<std::mutex> lock(m);
    const bool ok = cv.wait_for(lock, std::chrono::seconds(60), [&] {
      for (const auto& n : wait_for) {
        const auto it = states.find(n);
        // "waiting", "waiting for calibration", "starting", "stopped": not ready.
        if (it == states.end() || it->second.rfind("waiting", 0) == 0 || it->second == "starting" ||
            it->second == "stopped")
          return false;
      }
      return true;
    });
    if (!ok) {
      std::string missing;
      for (const auto& n : wait_for) {
        const auto it = states.find(n);
        if (it == states.end())
          missing += " " + n + " (never heard from)";
        else if (it->second.rfind("waiting", 0) == 0 || it->second == "starting" || it->second == "stopped")
          missing += " " + n + " (" + it->second + ")";
      }
      throw std::runtime_error("components not ready within 60 s:" + missing +
                               " (check the domain id, that they run, and with a keystore their permissions)");
    }
    if (lossless && !acks.waitForMatched(1, std::chrono::seconds(10)))
      throw std::runtime_error("no frame_ack writer matched (is msckf_backend running?)");
    // A component reports ready when its readers have matched our writers;
    // discovery is not symmetric in time, and a sample written before our
    // writer has matched a reader never reaches it (volatile durability):
    // in lossless mode the first frame would be lost and its ack never come.
    if (lossless &&
        !(cam0.waitForMatched(1, std::chrono::seconds(10)) && cam1.waitForMatched(1, std::chrono::seconds(10)) &&
          imu.waitForMatched(1, std::chrono::seconds(10))))
      throw std::runtime_error("no reader matched the image/IMU topics within 10 s");
  }

  uint64_t frames = 0, imu_count = 0, dropped = 0, late = 0, ack_timeouts = 0, missing_right = 0, skipped = 0;
  lmsckf::pipeline::InputGuard guard = ldds::makeInputGuard("replay");
  const Clock::time_point t_start = Clock::now();
  const int64_t steady0_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(t_start.time_since_epoch()).count();  // = steadyNowNs()
  sensor_msgs::msg::Image msg0, msg1;
  bool interrupted = false;
  std::atomic<bool> stop{false};
  std::thread sig([&] {
    ldds::waitForShutdown();
    stop = true;
    cv.notify_all();
  });

  auto waitAck = [&](int64_t t_ns) {
    std::unique_lock<std::mutex> lock(m);
    if (!cv.wait_for(lock, std::chrono::milliseconds(ack_timeout_ms), [&] { return stop || acked_t_ns >= t_ns; })) {
      ++ack_timeouts;
      std::cerr << "replay: no frame_ack for " << t_ns << " within " << ack_timeout_ms << " ms\n";
    }
  };

  const int64_t loop_shift_ns = span_ns + 50'000'000;
  const int64_t clock_t0_ns = po.start_ns;
  status.setDetail("clock_t0_ns", std::to_string(clock_t0_ns));
  status.setDetail("clock_steady0_ns", std::to_string(steady0_ns));
  status.setDetail("speed", lossless ? "0" : std::to_string(speed));
  status.setState("publishing");
  Clock::time_point last_progress = Clock::now();
  for (int loop = 0; loop < loops && !stop; ++loop) {
    const std::unique_ptr<lmsckf::SequencePlayer> player = source->play(po);
    const int64_t shift = static_cast<int64_t>(loop) * loop_shift_ns;
    lmsckf::SequencePlayer::Event ev;
    bool pending_ack = false;
    int64_t pending_t = 0;
    while (!stop) {
      bool have = false;
      try {
        have = player->next(ev);
      } catch (const lmsckf::InputError& e) {
        // A bad IMU row or an unreadable image: dropped, counted and named as
        // lmsckf_run does (the same input policy), so the graph gets the stream
        // lmsckf_run processes. The player has moved past it.
        guard.reject(e);
        ++skipped;
        continue;
      }
      if (!have) break;
      const int64_t t = (ev.kind == lmsckf::SequencePlayer::Event::Kind::kImu ? ev.imu.t_ns : ev.stereo.t_ns) + shift;
      const int64_t t_clip = t - shift;  // the clip's own time base (fault times)
      if (!lossless) {
        // Burst times count along the whole stream, not per loop: the schedule they move ahead must not
        // jump back at a loop's start.
        const double ahead_ns = faults.burstAheadS(t) * 1e9;
        const auto due = t_start + std::chrono::nanoseconds(
                                       static_cast<int64_t>((static_cast<double>(t - clock_t0_ns) - ahead_ns) / speed));
        const auto now = Clock::now();
        if (due > now)
          std::this_thread::sleep_until(due);  // pacing a real-time stream, not synchronization
        else if (now - due > std::chrono::milliseconds(20))
          ++late;
      }
      if (ev.kind == lmsckf::SequencePlayer::Event::Kind::kImu) {
        lmsckf::ImuSample s = ev.imu;
        s.t_ns = t;
        for (const auto& m_imu : faults.imu(ldds::toImuMsg(s, "imu0"), t_clip)) {
          if (!imu.write(m_imu)) ++dropped;
          ++imu_count;
        }
        if (pending_ack && t > pending_t) {
          waitAck(pending_t);
          pending_ack = false;
        }
        continue;
      }
      if (pending_ack) {  // no IMU sample between two frames
        waitAck(pending_t);
        pending_ack = false;
      }
      if (ev.stereo.cam0.empty()) {
        ++skipped;
        continue;
      }
      // cam1 first: cam0 completes the pair at the consumers in the common case.
      bool ok = true;
      if (ev.stereo.hasCam1()) {
        ldds::toImageMsg(ev.stereo.cam1, t, "cam1", msg1);
      } else {
        ++missing_right;
        msg1 = ldds::emptyImageMsg(t, "cam1");
      }
      if (faults.image(msg1, t_clip, false)) ok = cam1.write(msg1) && ok;
      ldds::toImageMsg(ev.stereo.cam0, t, "cam0", msg0);
      if (faults.image(msg0, t_clip, true)) ok = cam0.write(msg0) && ok;
      if (!faults.empty())
        for (const auto& [kind, n] : faults.counts()) status.setDetail("injected_" + kind, std::to_string(n));
      if (!ok) ++dropped;
      ++frames;
      status.countOut();
      if (lossless) {
        pending_ack = true;
        pending_t = t;
      }
      if (progress && Clock::now() - last_progress > std::chrono::seconds(1)) {
        last_progress = Clock::now();
        std::fprintf(stderr, "replay: loop %d/%d frame %zu/%zu (%.0f%%) imu %llu\n", loop + 1, loops,
                     player->framesDone(), player->framesTotal(),
                     100.0 * static_cast<double>(player->framesDone()) / static_cast<double>(player->framesTotal()),
                     static_cast<unsigned long long>(imu_count));
      }
    }
    if (pending_ack && !stop) waitAck(pending_t);
  }
  interrupted = stop;
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  // Reliable writers: make sure the last samples reached every reader.
  cam0.waitForAcknowledgments(std::chrono::seconds(2));
  cam1.waitForAcknowledgments(std::chrono::seconds(2));
  imu.waitForAcknowledgments(std::chrono::seconds(2));
  std::printf(
      "replay summary: %s, %llu frames (%llu without right image, %llu skipped), %llu IMU samples in %.2f s; "
      "dropped %llu, late %llu, ack timeouts %llu%s\n",
      lossless ? "lossless" : (rate == "realtime" ? "realtime" : rate.c_str()), static_cast<unsigned long long>(frames),
      static_cast<unsigned long long>(missing_right), static_cast<unsigned long long>(skipped),
      static_cast<unsigned long long>(imu_count), elapsed_s, static_cast<unsigned long long>(dropped),
      static_cast<unsigned long long>(late), static_cast<unsigned long long>(ack_timeouts),
      interrupted ? " (interrupted)" : "");
  std::fflush(stdout);
  if (guard.dropped() > 0) std::cerr << "replay: dropped inputs: " << guard.summary() << "\n";
  if (!faults.empty()) {
    std::printf("replay injected: %s\n", faults.summary().empty() ? "nothing" : faults.summary().c_str());
    std::fflush(stdout);
    for (const auto& [kind, n] : faults.counts()) status.setDetail("injected_" + kind, std::to_string(n));
  }
  status.stop();
  if (!stop) ldds::requestShutdown();
  sig.join();
  return (dropped == 0 && ack_timeouts == 0) ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "replay: " << e.what() << "\n";
    return 1;
  }
}
