// lmsckf_cyclone_listener: a ROS 2-style subscriber of /lmsckf/odometry built
// on Eclipse Cyclone DDS (C API, types from idlc), to prove that the Fast DDS
// graph is readable by the DDS under rmw_cyclonedds.
//
//   lmsckf_cyclone_listener --domain N --tum FILE --count N [--timeout-s S]
//
// DDS topic "rt/lmsckf/odometry", type "nav_msgs::msg::dds_::Odometry_", QoS
// of ROS 2's default profile (reliable, volatile, keep last 10). Writes TUM
// lines as lmsckf_odom_listener does ("t[s] x y z qx qy qz qw", 9 decimals)
// and one "cyclone_listener summary:" line with the pose count, the frame ids
// and the largest |covariance| entry seen. Once its reader has matched the
// odometry writer it reports state "ready" as "cyclone_listener" on
// rt/lmsckf/status (lmsckf_msgs/msg/ComponentStatus, the graph's QoS: reliable,
// transient local), so that lmsckf_replay --wait-for ...,cyclone_listener
// publishes nothing before this volatile reader can receive it. Exit 0 after
// --count poses; 1 on timeout.
#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "lmsckf_msgs/msg/ComponentStatus.h"
#include "nav_msgs/msg/Odometry.h"

namespace {

/// One ComponentStatus sample (name cyclone_listener) with `state`.
void publishStatus(dds_entity_t writer, const char* state, bool alive) {
  lmsckf_msgs_msg_dds__ComponentStatus_ s{};
  s.header.frame_id = const_cast<char*>("");
  s.name = const_cast<char*>("cyclone_listener");
  s.alive = alive;
  s.state = const_cast<char*>(state);
  dds_write(writer, &s);
}

int run(int argc, char** argv) {
  int domain = 0;
  long count = 0;
  double timeout_s = 60.0;
  std::string tum_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "cyclone_listener: %s needs a value\n", a.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--domain")
      domain = std::atoi(v.c_str());
    else if (a == "--count")
      count = std::atol(v.c_str());
    else if (a == "--tum")
      tum_file = v;
    else if (a == "--timeout-s")
      timeout_s = std::atof(v.c_str());
    else {
      std::fprintf(stderr, "cyclone_listener: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (count <= 0 || tum_file.empty()) {
    std::fprintf(stderr, "usage: lmsckf_cyclone_listener --domain N --tum FILE --count N [--timeout-s S]\n");
    return 2;
  }
  FILE* tum = std::fopen(tum_file.c_str(), "w");
  if (tum == nullptr) {
    std::fprintf(stderr, "cyclone_listener: %s: cannot open for writing\n", tum_file.c_str());
    return 2;
  }
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "cyclone_listener: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  const dds_entity_t topic =
      dds_create_topic(participant, &nav_msgs_msg_dds__Odometry__desc, "rt/lmsckf/odometry", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t status_topic =
      dds_create_topic(participant, &lmsckf_msgs_msg_dds__ComponentStatus__desc, "rt/lmsckf/status", nullptr, nullptr);
  const dds_entity_t status = dds_create_writer(participant, status_topic, qos, nullptr);
  dds_delete_qos(qos);
  if (topic < 0 || reader < 0 || status_topic < 0 || status < 0) {
    std::fprintf(stderr, "cyclone_listener: cannot create the odometry reader\n");
    dds_delete(participant);
    return 1;
  }
  // Events, not polling: one waitset for "matched" and "data available".
  dds_set_status_mask(reader, DDS_SUBSCRIPTION_MATCHED_STATUS | DDS_DATA_AVAILABLE_STATUS);
  const dds_entity_t waitset = dds_create_waitset(participant);
  dds_waitset_attach(waitset, reader, reader);

  long poses = 0;
  bool matched = false;
  std::string frame_id, child_frame_id;
  double max_abs_cov = 0.0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (poses < count) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) break;
    dds_waitset_wait(waitset, nullptr, 0, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
    dds_subscription_matched_status_t st;  // reading it also resets the waitset's trigger
    if (dds_get_subscription_matched_status(reader, &st) == DDS_RETCODE_OK && st.current_count > 0 && !matched) {
      matched = true;
      publishStatus(status, "ready", true);
      std::fprintf(stderr, "cyclone_listener: matched\n");
    }
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    for (;;) {
      const dds_return_t n = dds_take(reader, samples, infos, 16, 16);  // loaned samples
      if (n <= 0) break;
      for (int k = 0; k < n; ++k) {
        if (!infos[k].valid_data) continue;
        const auto* o = static_cast<const nav_msgs_msg_dds__Odometry_*>(samples[k]);
        const auto& p = o->pose.pose.position;
        const auto& q = o->pose.pose.orientation;
        const int64_t t_ns = int64_t{o->header.stamp.sec} * 1000000000LL + o->header.stamp.nanosec;
        const double t_s = static_cast<double>(t_ns) * 1e-9;  // as lmsckf::toSeconds
        std::fprintf(tum, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", t_s, p.x, p.y, p.z, q.x, q.y, q.z, q.w);
        frame_id = o->header.frame_id;
        child_frame_id = o->child_frame_id;
        for (double c : o->pose.covariance) max_abs_cov = std::max(max_abs_cov, std::fabs(c));
        ++poses;
      }
      dds_return_loan(reader, samples, n);
    }
  }
  std::fclose(tum);
  publishStatus(status, "stopped", false);
  std::printf("cyclone_listener summary: %ld poses, frame_id %s, child_frame_id %s, max |pose covariance| %.3g\n",
              poses, frame_id.c_str(), child_frame_id.c_str(), max_abs_cov);
  dds_delete(participant);
  return poses >= count ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return run(argc, argv);
}
