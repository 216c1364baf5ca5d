// lmsckf_cyclone_driver: a ROS 2-style camera + IMU driver built on Eclipse
// Cyclone DDS (C API, types from idlc): publishes a EuRoC-layout folder (or a
// ROS 1 bag) on rt/imu0 (sensor_msgs/msg/Imu), rt/cam0/image_raw and
// rt/cam1/image_raw (sensor_msgs/msg/Image, mono8) with ROS 2's sensor-data
// QoS (best effort, volatile, keep last 5), as the ROS 2 nodes in front of the
// Fast DDS graph would.
//
//   lmsckf_cyclone_driver --domain N --dataset DIR [--wait-for a,b,...] [--ack-timeout-ms N]
//
// The event order and content are lmsckf_replay's (same SequenceSource, same
// frame ids, same stamps, cam1 before cam0, a 0x0 image for a missing right
// image). Pacing is lmsckf_replay's lossless mode, so that a loaded machine
// changes the timing, never the result: before starting it waits until the
// --wait-for components report a ready state on rt/lmsckf/status and every
// writer has matched a reader; after each frame (and the one IMU sample past
// it) it waits for the backend's rt/lmsckf/frame_ack (reliable, volatile,
// keep last 50). Prints one "cyclone_driver summary:" line; exit 0 when every
// frame was acknowledged.
#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "dataset_bag/rosbag_source.h"
#include "lmsckf_msgs/msg/ComponentStatus.h"
#include "lmsckf_msgs/msg/FrameAck.h"
#include "sensor_msgs/msg/Image.h"
#include "sensor_msgs/msg/Imu.h"

namespace {

using Clock = std::chrono::steady_clock;

builtin_interfaces_msg_dds__Time_ timeMsg(int64_t t_ns) {
  int64_t sec = t_ns / 1000000000LL, nsec = t_ns % 1000000000LL;
  if (nsec < 0) {
    nsec += 1000000000LL;
    --sec;
  }
  builtin_interfaces_msg_dds__Time_ t;
  t.sec = static_cast<int32_t>(sec);
  t.nanosec = static_cast<uint32_t>(nsec);
  return t;
}

int64_t stampNs(const builtin_interfaces_msg_dds__Time_& t) {
  return int64_t{t.sec} * 1000000000LL + t.nanosec;
}

/// Writes `img` (mono8; empty = the 0x0 "missing right image") without copying the pixels.
dds_return_t writeImage(dds_entity_t writer, const cv::Mat& img, int64_t t_ns, const char* frame_id) {
  const cv::Mat c = img.empty() || img.isContinuous() ? img : img.clone();
  sensor_msgs_msg_dds__Image_ m{};
  m.header.stamp = timeMsg(t_ns);
  m.header.frame_id = const_cast<char*>(frame_id);
  m.height = static_cast<uint32_t>(c.rows);
  m.width = static_cast<uint32_t>(c.cols);
  m.encoding = const_cast<char*>("mono8");
  m.is_bigendian = 0;
  m.step = static_cast<uint32_t>(c.cols);
  m.data._length = m.data._maximum = static_cast<uint32_t>(c.total());
  m.data._buffer = c.empty() ? nullptr : const_cast<uint8_t*>(c.data);
  m.data._release = false;
  return dds_write(writer, &m);
}

dds_return_t writeImu(dds_entity_t writer, const lmsckf::ImuSample& s) {
  sensor_msgs_msg_dds__Imu_ m{};
  m.header.stamp = timeMsg(s.t_ns);
  m.header.frame_id = const_cast<char*>("imu0");
  m.orientation.w = 1.0;
  m.orientation_covariance[0] = -1.0;  // ROS: orientation not provided
  m.angular_velocity.x = s.gyro_radps.x();
  m.angular_velocity.y = s.gyro_radps.y();
  m.angular_velocity.z = s.gyro_radps.z();
  m.linear_acceleration.x = s.acc_mps2.x();
  m.linear_acceleration.y = s.acc_mps2.y();
  m.linear_acceleration.z = s.acc_mps2.z();
  return dds_write(writer, &m);
}

std::set<std::string> splitNames(const std::string& s) {
  std::set<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.insert(item);
  return out;
}

/// The driver's DDS side: writers, the status and ack readers, one waitset.
class Driver {
 public:
  explicit Driver(int domain) {
    participant_ = check(dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr), "participant");
    dds_qos_t* sensor = dds_create_qos();  // rmw_qos_profile_sensor_data
    dds_qset_reliability(sensor, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(sensor, DDS_DURABILITY_VOLATILE);
    dds_qset_history(sensor, DDS_HISTORY_KEEP_LAST, 5);
    auto writer = [&](const dds_topic_descriptor_t* desc, const char* name) {
      const dds_entity_t t = check(dds_create_topic(participant_, desc, name, nullptr, nullptr), name);
      return check(dds_create_writer(participant_, t, sensor, nullptr), name);
    };
    cam0_ = writer(&sensor_msgs_msg_dds__Image__desc, "rt/cam0/image_raw");
    cam1_ = writer(&sensor_msgs_msg_dds__Image__desc, "rt/cam1/image_raw");
    imu_ = writer(&sensor_msgs_msg_dds__Imu__desc, "rt/imu0");
    dds_delete_qos(sensor);
    // The graph's own QoS for these two (docs/dds.md): status reliable +
    // transient local (the last state of every component on join), frame_ack
    // reliable + volatile.
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
    const dds_entity_t ts = check(dds_create_topic(participant_, &lmsckf_msgs_msg_dds__ComponentStatus__desc,
                                                   "rt/lmsckf/status", nullptr, nullptr),
                                  "rt/lmsckf/status");
    status_ = check(dds_create_reader(participant_, ts, q, nullptr), "rt/lmsckf/status");
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 50);
    const dds_entity_t ta = check(
        dds_create_topic(participant_, &lmsckf_msgs_msg_dds__FrameAck__desc, "rt/lmsckf/frame_ack", nullptr, nullptr),
        "rt/lmsckf/frame_ack");
    acks_ = check(dds_create_reader(participant_, ta, q, nullptr), "rt/lmsckf/frame_ack");
    dds_delete_qos(q);
    waitset_ = dds_create_waitset(participant_);
    for (dds_entity_t w : {cam0_, cam1_, imu_}) {
      dds_set_status_mask(w, DDS_PUBLICATION_MATCHED_STATUS);
      dds_waitset_attach(waitset_, w, w);
    }
    for (dds_entity_t r : {status_, acks_}) {
      dds_set_status_mask(r, DDS_SUBSCRIPTION_MATCHED_STATUS | DDS_DATA_AVAILABLE_STATUS);
      dds_waitset_attach(waitset_, r, r);
    }
  }
  ~Driver() { dds_delete(participant_); }
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  dds_entity_t cam0() const { return cam0_; }
  dds_entity_t cam1() const { return cam1_; }
  dds_entity_t imu() const { return imu_; }
  int64_t ackedNs() const { return acked_ns_; }
  const std::map<std::string, std::string>& states() const { return states_; }
  bool allMatched() const { return matched(cam0_) && matched(cam1_) && matched(imu_) && matched(acks_); }

  /// Handles DDS events (statuses, acks) until `done` holds or `timeout` passes.
  bool waitUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    for (;;) {
      drain();
      if (done()) return true;
      const auto left = end - Clock::now();
      if (left <= Clock::duration::zero()) return false;
      dds_waitset_wait(waitset_, nullptr, 0, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
    }
  }

 private:
  static dds_entity_t check(dds_entity_t e, const std::string& what) {
    if (e < 0) throw std::runtime_error("cyclone: cannot create " + what + ": " + dds_strretcode(-e));
    return e;
  }
  bool matched(dds_entity_t e) const {
    if (e == acks_) {
      dds_subscription_matched_status_t s;
      return dds_get_subscription_matched_status(e, &s) == DDS_RETCODE_OK && s.current_count > 0;
    }
    dds_publication_matched_status_t s;
    return dds_get_publication_matched_status(e, &s) == DDS_RETCODE_OK && s.current_count > 0;
  }
  /// Takes every pending status and ack (loaned samples) and resets the
  /// matched statuses, so that the waitset blocks until the next event.
  void drain() {
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    for (dds_return_t n; (n = dds_take(status_, samples, infos, 16, 16)) > 0; dds_return_loan(status_, samples, n))
      for (int k = 0; k < n; ++k)
        if (infos[k].valid_data) {
          const auto* s = static_cast<const lmsckf_msgs_msg_dds__ComponentStatus_*>(samples[k]);
          states_[s->name] = s->alive ? s->state : "stopped";
        }
    for (dds_return_t n; (n = dds_take(acks_, samples, infos, 16, 16)) > 0; dds_return_loan(acks_, samples, n))
      for (int k = 0; k < n; ++k)
        if (infos[k].valid_data)
          acked_ns_ = std::max(acked_ns_,
                               stampNs(static_cast<const lmsckf_msgs_msg_dds__FrameAck_*>(samples[k])->header.stamp));
    for (dds_entity_t e : {cam0_, cam1_, imu_, status_, acks_}) {
      uint32_t changed = 0;
      dds_take_status(e, &changed, DDS_PUBLICATION_MATCHED_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS);
    }
  }

  dds_entity_t participant_ = 0, cam0_ = 0, cam1_ = 0, imu_ = 0, status_ = 0, acks_ = 0, waitset_ = 0;
  std::map<std::string, std::string> states_;
  int64_t acked_ns_ = INT64_MIN;
};

int run(int argc, char** argv) {
  int domain = 0;
  std::string dataset;
  std::set<std::string> wait_for = {"msckf_backend"};
  int ack_timeout_ms = 5000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) throw lmsckf::InputError(a, "needs a value");
    const std::string v = argv[++i];
    if (a == "--domain")
      domain = std::stoi(v);
    else if (a == "--dataset")
      dataset = v;
    else if (a == "--wait-for")
      wait_for = splitNames(v);
    else if (a == "--ack-timeout-ms")
      ack_timeout_ms = std::stoi(v);
    else
      throw lmsckf::InputError(a, "unknown argument");
  }
  if (dataset.empty()) throw lmsckf::InputError("--dataset", "is required (a EuRoC-layout folder or a ROS 1 .bag)");
  const std::unique_ptr<lmsckf::SequenceSource> source = lmsckf::openSequence(dataset);
  Driver dds(domain);
  const bool ready = dds.waitUntil(
      [&] {
        for (const auto& n : wait_for) {
          const auto it = dds.states().find(n);
          if (it == dds.states().end() || it->second == "waiting" || it->second == "starting" ||
              it->second == "stopped")
            return false;
        }
        return dds.allMatched();
      },
      std::chrono::seconds(60));
  if (!ready) throw std::runtime_error("components not ready / not matched within 60 s");

  uint64_t frames = 0, imu_count = 0, failed = 0, skipped = 0, ack_timeouts = 0;
  auto waitAck = [&](int64_t t_ns) {
    if (!dds.waitUntil([&] { return dds.ackedNs() >= t_ns; }, std::chrono::milliseconds(ack_timeout_ms))) {
      ++ack_timeouts;
      std::cerr << "cyclone_driver: no frame_ack for " << t_ns << " within " << ack_timeout_ms << " ms\n";
    }
  };
  const auto t0 = Clock::now();
  const std::unique_ptr<lmsckf::SequencePlayer> player = source->play(lmsckf::SequencePlayer::Options{});
  lmsckf::SequencePlayer::Event ev;
  bool pending = false;
  int64_t pending_t = 0;
  for (;;) {
    bool have = false;
    try {
      have = player->next(ev);
    } catch (const lmsckf::InputError& e) {
      std::cerr << "cyclone_driver: skipped: " << e.what() << "\n";
      ++skipped;
      continue;
    }
    if (!have) break;
    if (ev.kind == lmsckf::SequencePlayer::Event::Kind::kImu) {
      if (writeImu(dds.imu(), ev.imu) < 0) ++failed;
      ++imu_count;
      if (pending && ev.imu.t_ns > pending_t) {
        waitAck(pending_t);
        pending = false;
      }
      continue;
    }
    if (pending) {
      waitAck(pending_t);
      pending = false;
    }
    if (ev.stereo.cam0.empty()) {
      ++skipped;
      continue;
    }
    if (writeImage(dds.cam1(), ev.stereo.cam1, ev.stereo.t_ns, "cam1") < 0) ++failed;
    if (writeImage(dds.cam0(), ev.stereo.cam0, ev.stereo.t_ns, "cam0") < 0) ++failed;
    ++frames;
    pending = true;
    pending_t = ev.stereo.t_ns;
  }
  if (pending) waitAck(pending_t);
  std::printf(
      "cyclone_driver summary: %llu frames, %llu IMU samples in %.2f s; write failures %llu, skipped %llu, "
      "ack timeouts %llu\n",
      static_cast<unsigned long long>(frames), static_cast<unsigned long long>(imu_count),
      std::chrono::duration<double>(Clock::now() - t0).count(), static_cast<unsigned long long>(failed),
      static_cast<unsigned long long>(skipped), static_cast<unsigned long long>(ack_timeouts));
  return failed == 0 && ack_timeouts == 0 ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "cyclone_driver: " << e.what() << "\n";
    return 1;
  }
}
