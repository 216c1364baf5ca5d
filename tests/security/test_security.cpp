// DDS-Security of the component graph (launch_cfg/one_host_secure.yaml; keystore
// made at test time by tools/security/create_keystore.sh, nothing committed):
//  * the secure graph in lossless mode gives lmsckf_run's trajectory, which the
//    plain graph gives too (test_graph: 0 mm);
//  * meanwhile a participant without credentials discovers no endpoint,
//    receives no odometry and its /imu0 writer matches nobody (its fake samples
//    leave the trajectory unchanged), and a participant with a valid identity
//    whose permissions do not grant /imu0 or /lmsckf/odometry cannot create
//    those endpoints;
//  * a tampered or unsigned permissions file and an expired certificate stop a
//    component at start with an error naming the file;
//  * control for the two-host wire test: the pose search finds the poses in a
//    plaintext (CDR) nav_msgs/Odometry.
#include <fastrtps/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dds/conversions.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "graph/graph_test_support.h"
#include "security/wire_evidence.h"

namespace {

using namespace lmsckf::test::graph;
using namespace std::chrono_literals;
namespace ldds = lmsckf::dds;
namespace sec = lmsckf::test::security;

/// Counts what a participant discovers.
struct DiscoverySpy : ldds::fdds::DomainParticipantListener {
  void on_participant_discovery(ldds::fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) ++participants;
  }
  // Fast DDS reports the participant's own endpoints too: only others count.
  void on_subscriber_discovery(ldds::fdds::DomainParticipant* p,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (info.info.guid().guidPrefix != p->guid().guidPrefix) ++endpoints;
  }
  void on_publisher_discovery(ldds::fdds::DomainParticipant* p,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.info.guid().guidPrefix != p->guid().guidPrefix) ++endpoints;
  }
  std::atomic<int> participants{0}, endpoints{0};
};

class SecureGraph : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* exe :
         {"lmsckf_launch", "lmsckf_stereo_enhancer", "lmsckf_feature_tracker", "lmsckf_gyro_bias_corrector",
          "lmsckf_msckf_backend", "lmsckf_replay", "lmsckf_odom_listener", "lmsckf_run", "lmsckf_synth"})
      if (!fs::exists(kBin + "/" + exe)) GTEST_SKIP() << exe << " not built";
    dir_ = fs::temp_directory_path() / ("lmsckf_security_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    domain_ = std::to_string(1 + (getpid() + 53) % 232);
    keystore_ = (dir_ / "keystore").string();
    ASSERT_EQ(runCommand({"bash", kSrc + "/tools/security/create_keystore.sh", keystore_}, log("keystore")), 0)
        << slurp(log("keystore"));
  }
  void TearDown() override {
    for (const Child& c : children_) stop(c);
    if (!HasFailure() && !dir_.empty()) fs::remove_all(dir_);
  }
  std::string log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  /// create_enclave.sh KEYSTORE ENCLAVE args...
  void addEnclave(const std::string& enclave, std::vector<std::string> args) {
    args.insert(args.begin(), {"bash", kSrc + "/tools/security/create_enclave.sh", keystore_, enclave});
    ASSERT_EQ(runCommand(args, log("enclave")), 0) << slurp(log("enclave"));
  }
  /// Starts lmsckf_odom_listener with `enclave`; returns its exit status and output.
  std::pair<int, std::string> listenerWith(const std::string& enclave, const std::string& name) {
    const Child c =
        spawn("lmsckf_odom_listener",
              {"--domain", domain_, "--keystore", keystore_, "--enclave", enclave, "--count", "1"}, log(name));
    const int rc = waitChild(c, 30s);
    return {rc, slurp(log(name))};
  }
  fs::path dir_;
  std::string domain_, keystore_;
  std::vector<Child> children_;
};

TEST_F(SecureGraph, LosslessReplayMatchesThePlainTrajectoryAndOutsidersGetNothingInOrOut) {
  const std::string clip = (dir_ / "clip").string();
  std::string err = makeClip(clip, log("synth"));
  ASSERT_TRUE(err.empty()) << err;
  const std::string ref = (dir_ / "ref.tum").string();
  err = runReference(clip, ref, log("run"));
  ASSERT_TRUE(err.empty()) << err;
  const auto expected = readTum(ref);
  ASSERT_GT(expected.size(), 10u);
  // A valid identity of the same CA, allowed only /lmsckf/status.
  addEnclave("/lmsckf/intruder", {"--publish", "/lmsckf/status", "--subscribe", "/lmsckf/status"});

  // The outsider: no credentials, same domain and transports.
  ldds::ParticipantConfig plain_cfg;
  plain_cfg.domain_id = std::stoi(domain_);
  plain_cfg.name = "outsider";
  ldds::Participant outsider(plain_cfg);
  DiscoverySpy spy;
  outsider.get()->set_listener(&spy);
  std::atomic<int> odometry_received{0};
  ldds::Reader<nav_msgs::msg::Odometry> odom(
      outsider, ldds::rosTopic(ldds::topic::kOdometry), ldds::StreamQos::estimate(10),
      [&](const nav_msgs::msg::Odometry&, const ldds::fdds::SampleInfo&) { ++odometry_received; });
  ldds::Writer<sensor_msgs::msg::Imu> fake_imu(outsider, ldds::rosTopic(ldds::topic::kImu),
                                               ldds::StreamQos::sensor(true, 400));

  // The insider without the permission.
  ldds::ParticipantConfig intruder_cfg = plain_cfg;
  intruder_cfg.name = "intruder";
  intruder_cfg.keystore = keystore_;
  intruder_cfg.enclave = "/lmsckf/intruder";
  ldds::Participant intruder(intruder_cfg);
  EXPECT_THROW(ldds::Writer<sensor_msgs::msg::Imu>(intruder, ldds::rosTopic(ldds::topic::kImu),
                                                   ldds::StreamQos::sensor(true, 400)),
               std::runtime_error);
  EXPECT_THROW(ldds::Reader<nav_msgs::msg::Odometry>(
                   intruder, ldds::rosTopic(ldds::topic::kOdometry), ldds::StreamQos::estimate(10),
                   [](const nav_msgs::msg::Odometry&, const ldds::fdds::SampleInfo&) {}),
               std::runtime_error);
  // ... while what it is granted works (the identity itself is accepted).
  EXPECT_NO_THROW(ldds::Writer<lmsckf_msgs::msg::ComponentStatus>(intruder, ldds::rosTopic(ldds::topic::kStatus),
                                                                  ldds::StreamQos::estimate(1)));

  // Fake IMU samples (stamps inside the clip, 5 g of acceleration) for as long as the graph runs.
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  size_t fakes = 0;
  std::thread injector([&] {
    lmsckf::ImuSample s;
    s.acc_mps2 = {49.0, 0.0, 0.0};
    s.t_ns = expected.begin()->first * 1000;
    std::unique_lock<std::mutex> lock(m);
    while (!cv.wait_for(lock, 2ms, [&] { return done; })) {  // a 500 Hz stream, not synchronization
      s.t_ns += 1'000'000;
      fake_imu.write(ldds::toImuMsg(s, "imu0"));
      ++fakes;
    }
  });

  const std::string got = (dir_ / "graph.tum").string();
  // The planner side in its own launcher (as on another host): restarted if
  // its handshake with the backend stalls (dds/peer_monitor.h).
  children_.push_back(
      spawn("lmsckf_launch",
            {kSrc + "/launch_cfg/one_host_secure.yaml", "--domain", domain_, "--only", "odom_listener", "--set",
             "keystore=" + keystore_, "--set", "tum=" + got, "--set", "count=" + std::to_string(expected.size())},
            log("odom_listener")));
  const Child graph = spawn("lmsckf_launch",
                            {kSrc + "/launch_cfg/one_host_secure.yaml", "--domain", domain_, "--only",
                             "stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend,replay", "--set",
                             "keystore=" + keystore_, "--set", "dataset=" + clip, "--set", "rate=lossless"},
                            log("launch"));
  EXPECT_EQ(waitChild(graph, 150s), 0) << slurp(log("launch"));
  EXPECT_EQ(reap(children_.back(), 20s), 0) << slurp(log("odom_listener"));
  {
    std::lock_guard<std::mutex> lock(m);
    done = true;
  }
  cv.notify_all();
  injector.join();
  const std::string launch_log = slurp(log("launch"));
  EXPECT_NE(launch_log.find("dropped 0, late 0, ack timeouts 0"), std::string::npos) << launch_log;

  const auto actual = readTum(got);
  ASSERT_EQ(actual.size(), expected.size()) << launch_log;
  const TrajectoryDiff diff = comparePositions(expected, actual);
  ASSERT_TRUE(diff.missing_us.empty()) << "pose at t=" << diff.missing_us.front() << " us missing";
  EXPECT_LE(diff.max_position_m, 1e-3);
  EXPECT_GT(fakes, 0u);
  EXPECT_EQ(odometry_received.load(), 0);
  EXPECT_EQ(odom.matched(), 0);
  EXPECT_EQ(fake_imu.matched(), 0);
  EXPECT_EQ(spy.endpoints.load(), 0);
  std::cout << "secure graph vs lmsckf_run: " << diff.compared << " poses, max position difference "
            << diff.max_position_m * 1e3 << " mm; outsider: " << fakes << " fake IMU samples matched by nobody, "
            << odometry_received << " odometry received, " << spy.endpoints << " endpoints discovered ("
            << spy.participants << " participant announcements seen: SPDP is plaintext by the standard)\n";
}

TEST_F(SecureGraph, TamperedOrUnsignedPermissionsAndAnExpiredCertificateAreRefusedAtStartNamingTheFile) {
  // Tampered: a granted topic rewritten after signing.
  addEnclave("/lmsckf/tampered", {"--publish", "/lmsckf/status"});
  const std::string tampered = keystore_ + "/enclaves/lmsckf/tampered/permissions.p7s";
  std::string doc = slurp(tampered);
  const size_t at = doc.find("rt/lmsckf/status");
  ASSERT_NE(at, std::string::npos);
  doc.replace(at, std::string("rt/lmsckf/status").size(), "rt/imu0");
  std::ofstream(tampered, std::ios::trunc) << doc;
  // Unsigned: the plain XML where the signed document belongs.
  addEnclave("/lmsckf/unsigned", {"--publish", "/lmsckf/status"});
  const std::string unsigned_p7s = keystore_ + "/enclaves/lmsckf/unsigned/permissions.p7s";
  fs::copy_file(keystore_ + "/enclaves/lmsckf/unsigned/permissions.xml", unsigned_p7s,
                fs::copy_options::overwrite_existing);
  // Expired: a certificate whose validity ended yesterday.
  addEnclave("/lmsckf/expired", {"--publish", "/lmsckf/status", "--expired"});
  const std::string expired_cert = keystore_ + "/enclaves/lmsckf/expired/cert.pem";

  const auto [rc_t, out_t] = listenerWith("/lmsckf/tampered", "tampered");
  EXPECT_EQ(rc_t, 1) << out_t;
  EXPECT_NE(out_t.find(tampered + ": signature does not verify"), std::string::npos) << out_t;
  const auto [rc_u, out_u] = listenerWith("/lmsckf/unsigned", "unsigned");
  EXPECT_EQ(rc_u, 1) << out_u;
  EXPECT_NE(out_u.find(unsigned_p7s + ": is not an S/MIME signed document"), std::string::npos) << out_u;
  const auto [rc_e, out_e] = listenerWith("/lmsckf/expired", "expired");
  EXPECT_EQ(rc_e, 1) << out_e;
  EXPECT_NE(out_e.find(expired_cert + ": certificate refused: certificate has expired"), std::string::npos) << out_e;
}

TEST(WireEvidence, PoseSearchAndFrameIdFindAPlaintextOdometryMessage) {
  lmsckf::OdometryEstimate o;
  o.t_ns = 1'403'715'275'212'143'183;
  o.p_W_B = {-0.000169248, -0.006253113, 0.008663412};
  const nav_msgs::msg::Odometry msg = ldds::toOdometryMsg(o, "world", "imu0");
  nav_msgs::msg::OdometryPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      type.getSerializedSizeProvider(const_cast<nav_msgs::msg::Odometry*>(&msg))());
  ASSERT_TRUE(type.serialize(const_cast<nav_msgs::msg::Odometry*>(&msg), &payload));
  std::mt19937 rng(7);
  std::vector<unsigned char> bytes(100000);
  for (auto& b : bytes) b = static_cast<unsigned char>(rng());
  EXPECT_TRUE(sec::findPoseBytes(bytes, {{o.p_W_B.x(), o.p_W_B.y(), o.p_W_B.z()}}).empty());
  EXPECT_FALSE(sec::contains(bytes, sec::cdrString("world")));
  const size_t at = 4321;  // any offset: fragments and headers shift it
  std::copy(payload.data, payload.data + payload.length, bytes.begin() + at);
  const auto hits = sec::findPoseBytes(bytes, {{o.p_W_B.x(), o.p_W_B.y(), o.p_W_B.z()}});
  EXPECT_TRUE(sec::contains(bytes, sec::cdrString("world")));  // the header.frame_id marker
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_GT(hits[0], at);
  EXPECT_LT(hits[0], at + payload.length);
}

}  // namespace
