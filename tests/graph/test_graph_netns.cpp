// The component graph on two "hosts": two network namespaces linked by a
// veth pair, each side started by lmsckf_launch from launch_cfg/two_hosts.yaml
// exactly as on two machines:
//   sensor    (10.77.0.1, --host sensor):    lmsckf_replay, stereo_enhancer
//   estimator (10.77.0.2, --host estimator): gyro_bias_corrector, feature_tracker,
//                                            msckf_backend, odom_listener
// Network namespaces share /dev/shm, so each side also gets its own mount
// namespace with a private tmpfs on /dev/shm: Fast DDS' shared-memory
// transport works inside a side and cannot cross; everything between the
// sides must go over UDPv4 on the veth. The test checks that (distinct
// /dev/shm devices, veth byte counter >= the image payload) and that the
// lossless replay reproduces lmsckf_run on the same clip (<= 1 mm per pose).
// Discovery is the deployment default (multicast, domain 7 of the graph
// file); the namespaces see no other network, so nothing can cross-talk.
// The same with DDS-Security (two_hosts_secure.yaml, a keystore made at test
// time): same trajectory, and a capture of every packet on the veth holds no
// pose of the trajectory and no odometry topic name, although the odometry
// crosses it (a second listener on the sensor side receives it).
// Needs root (ip netns, mount); skips with the reason otherwise.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "graph/graph_test_support.h"
#include "security/wire_evidence.h"

namespace {

using namespace lmsckf::test::graph;
using namespace std::chrono_literals;

/// iproute2's `ip` (root's PATH has /usr/sbin, a test runner's may not).
const std::string& ipTool() {
  static const std::string ip = [] {
    for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
      if (access(p, X_OK) == 0) return std::string(p);
    return std::string("ip");
  }();
  return ip;
}

/// Two network namespaces "<prefix>-sensor" / "<prefix>-estimator" joined by
/// a veth pair (veth-sensor 10.77.0.1/24 <-> veth-estimator 10.77.0.2/24, the
/// addresses of two_hosts.yaml). The destructor kills whatever still runs in
/// them and deletes them (the veth pair goes with them).
class TwoHostNetwork {
 public:
  static constexpr const char* kSensorIf = "veth-sensor";
  static constexpr const char* kEstimatorIf = "veth-estimator";

  TwoHostNetwork(std::string prefix, std::string log) : prefix_(std::move(prefix)), log_(std::move(log)) {}
  ~TwoHostNetwork() { destroy(); }
  TwoHostNetwork(const TwoHostNetwork&) = delete;
  TwoHostNetwork& operator=(const TwoHostNetwork&) = delete;

  const std::string& sensor() const { return names_[0]; }
  const std::string& estimator() const { return names_[1]; }

  /// "" on success, else why the namespaces could not be made (the caller skips).
  std::string create() {
    removeStale();
    for (const char* side : {"sensor", "estimator"}) {
      const std::string ns = prefix_ + "-" + side;
      if (run({ipTool(), "netns", "add", ns}) != 0) return "`ip netns add " + ns + "` failed:\n" + slurp(log_);
      created_.push_back(ns);
    }
    names_ = {created_[0], created_[1]};
    const std::vector<std::vector<std::string>> steps = {
        {ipTool(), "link", "add", kSensorIf, "netns", sensor(), "type", "veth", "peer", "name", kEstimatorIf, "netns",
         estimator()},
        {ipTool(), "-n", sensor(), "addr", "add", "10.77.0.1/24", "dev", kSensorIf},
        {ipTool(), "-n", estimator(), "addr", "add", "10.77.0.2/24", "dev", kEstimatorIf},
        {ipTool(), "-n", sensor(), "link", "set", "lo", "up"},
        {ipTool(), "-n", estimator(), "link", "set", "lo", "up"},
        {ipTool(), "-n", sensor(), "link", "set", kSensorIf, "up"},
        {ipTool(), "-n", estimator(), "link", "set", kEstimatorIf, "up"},
        // The private /dev/shm of a side must be mountable (not in every container).
        {ipTool(), "netns", "exec", sensor(), "unshare", "--mount", "--propagation", "private", "mount", "-t", "tmpfs",
         "lmsckf_shm", "/dev/shm"},
    };
    for (const auto& s : steps) {
      if (run(s) != 0) {
        std::string cmd;
        for (const auto& a : s) cmd += " " + a;
        return "`" + cmd.substr(1) + "` failed:\n" + slurp(log_);
      }
    }
    return "";
  }

  /// The argv that runs `argv` inside namespace `ns` with a private tmpfs on
  /// /dev/shm; its st_dev is written to `dev_file` first (evidence).
  static std::vector<std::string> inSide(const std::string& ns, const std::string& dev_file,
                                         std::vector<std::string> argv) {
    // sh: mount, record the tmpfs' device, then become the command (same pid).
    const std::string script =
        "mount -t tmpfs -o size=256m,mode=1777 lmsckf_shm /dev/shm && stat -c %d /dev/shm > \"$1\" && shift && "
        "exec \"$@\"";
    std::vector<std::string> out = {ipTool(),  "netns", "exec", ns,     "unshare", "--mount", "--propagation",
                                    "private", "sh",    "-c",   script, "sh",      dev_file};
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  }

  /// A counter of interface `dev` in namespace `ns` (e.g. "rx_bytes"); -1 when unreadable.
  long long counter(const std::string& ns, const std::string& dev, const std::string& name) const {
    const std::string out = log_ + ".counter";
    std::error_code ec;
    fs::remove(out, ec);
    if (runCommand({ipTool(), "netns", "exec", ns, "cat", "/sys/class/net/" + dev + "/statistics/" + name}, out) != 0)
      return -1;
    try {
      return std::stoll(slurp(out));
    } catch (const std::exception&) {
      return -1;
    }
  }

  void destroy() {
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) removeNamespace(*it);
    created_.clear();
  }

 private:
  int run(const std::vector<std::string>& argv) const { return runCommand(argv, log_); }

  /// Kills what still runs in `ns` (only processes this test started end up
  /// there) and deletes it; the veth end inside goes with it.
  void removeNamespace(const std::string& ns) const {
    const std::string pids = log_ + ".pids";
    std::error_code ec;
    fs::remove(pids, ec);
    if (runCommand({ipTool(), "netns", "pids", ns}, pids) == 0) {
      std::ifstream in(pids);
      for (long pid = 0; in >> pid;)
        if (pid > 1) kill(static_cast<pid_t>(pid), SIGKILL);
    }
    run({ipTool(), "netns", "del", ns});
  }

  /// Namespaces left by an earlier run of this test that was killed before
  /// its destructor ran: "lmsckf-netns-<pid>-<side>" whose pid is gone.
  void removeStale() const {
    const std::string list = log_ + ".list";
    std::error_code ec;
    fs::remove(list, ec);
    if (runCommand({ipTool(), "netns", "list"}, list) != 0) return;
    std::ifstream in(list);
    const std::regex re("^(lmsckf-netns-([0-9]+)-(sensor|estimator))\\b");
    for (std::string line; std::getline(in, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, re)) continue;
      const pid_t owner = static_cast<pid_t>(std::stol(m[2]));
      if (kill(owner, 0) != 0 && errno == ESRCH) removeNamespace(m[1]);
    }
  }

  std::string prefix_, log_;
  std::vector<std::string> created_;
  std::vector<std::string> names_;
};

/// Width x height of a PNG (from its IHDR chunk); 0 when not a PNG.
uint64_t pngPixels(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char h[24] = {};
  if (!in.read(reinterpret_cast<char*>(h), sizeof h) || h[1] != 'P' || h[2] != 'N' || h[3] != 'G') return 0;
  auto be32 = [&](int o) {
    return (uint64_t{h[o]} << 24) | (uint64_t{h[o + 1]} << 16) | (uint64_t{h[o + 2]} << 8) | uint64_t{h[o + 3]};
  };
  return be32(16) * be32(20);
}

/// Bytes of all mono8 images of the clip (both cameras): what the enhancer
/// publishes to the tracker at least once.
uint64_t imagePayloadBytes(const std::string& clip) {
  uint64_t total = 0;
  for (const char* cam : {"cam0", "cam1"})
    for (const auto& e : fs::directory_iterator(fs::path(clip) / "mav0" / cam / "data")) total += pngPixels(e.path());
  return total;
}

long long fileNumber(const std::string& file) {
  try {
    return std::stoll(slurp(file));
  } catch (const std::exception&) {
    return -1;
  }
}

class GraphTwoHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* exe : {"lmsckf_launch", "lmsckf_folder_to_bag", "lmsckf_stereo_enhancer", "lmsckf_feature_tracker",
                            "lmsckf_gyro_bias_corrector", "lmsckf_msckf_backend", "lmsckf_replay",
                            "lmsckf_odom_listener", "lmsckf_run", "lmsckf_synth"})
      if (!fs::exists(kBin + "/" + exe)) GTEST_SKIP() << exe << " not built";
    if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns and mount (euid " << geteuid() << ")";
    dir_ = fs::temp_directory_path() / ("lmsckf_graph_netns_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    net_ = std::make_unique<TwoHostNetwork>("lmsckf-netns-" + std::to_string(getpid()), (dir_ / "ip.log").string());
    const std::string why = net_->create();
    if (!why.empty()) GTEST_SKIP() << "cannot make two network namespaces with private /dev/shm: " << why;
    clip_ = (dir_ / "clip").string();
    const std::string err = makeClip(clip_, (dir_ / "synth.log").string());
    ASSERT_TRUE(err.empty()) << err;
  }
  void TearDown() override {
    for (const Child& c : sides_) stop(c);
    net_.reset();  // kills leftovers, deletes namespaces and veth
    if (!HasFailure() && !dir_.empty()) fs::remove_all(dir_);
  }
  /// lmsckf_launch `graph` (launch_cfg/) --host `side` inside its namespace.
  Child startSide(const std::string& ns, const std::string& side, const std::vector<std::string>& sets,
                  const std::string& graph = "two_hosts.yaml") {
    std::vector<std::string> argv = {kBin + "/lmsckf_launch", kSrc + "/launch_cfg/" + graph, "--host", side};
    for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
    Child c = spawnCommand(TwoHostNetwork::inSide(ns, (dir_ / (side + ".shm_dev")).string(), argv),
                           (dir_ / (side + ".log")).string());
    c.name = side;
    return c;
  }
  fs::path dir_;
  std::string clip_;
  std::unique_ptr<TwoHostNetwork> net_;
  std::vector<Child> sides_;
};

TEST_F(GraphTwoHosts, LosslessReplayAcrossNamespacesOverUdpReproducesLmsckfRun) {
  const std::string ref = (dir_ / "ref.tum").string();
  const std::string err = runReference(clip_, ref, (dir_ / "run.log").string());
  ASSERT_TRUE(err.empty()) << err;
  const auto expected = readTum(ref);
  ASSERT_GT(expected.size(), 10u) << "lmsckf_run produced too few poses to compare";

  const long long rx_before = net_->counter(net_->estimator(), TwoHostNetwork::kEstimatorIf, "rx_bytes");
  ASSERT_GE(rx_before, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string got = (dir_ / "graph.tum").string();
  // The sensor side replays the clip as a bag (calibration from the clip's folder); the
  // estimator side is given no dataset and no calibration: it takes it from the graph.
  const std::string bag = (dir_ / "clip.bag").string();
  ASSERT_EQ(
      runCommand({kBin + "/lmsckf_folder_to_bag", "--dataset", clip_, "--out", bag}, (dir_ / "to_bag.log").string()), 0)
      << slurp((dir_ / "to_bag.log").string());
  sides_.push_back(startSide(net_->estimator(), "estimator",
                             {"tum=" + got, "count=" + std::to_string(expected.size()),
                              // as test_graph.cpp: the last frame is released long before the replay's ack timeout
                              "max_wait_ms=1000"}));
  sides_.push_back(startSide(net_->sensor(), "sensor", {"dataset=" + bag, "calib=" + clip_, "rate=lossless"}));
  const std::string sensor_log = (dir_ / "sensor.log").string(), estimator_log = (dir_ / "estimator.log").string();
  // The sensor side ends when the replay has had every frame acknowledged; the
  // estimator side when the listener has all poses.
  EXPECT_EQ(reap(sides_[1], 150s), 0) << slurp(sensor_log);
  EXPECT_EQ(reap(sides_[0], 30s), 0) << slurp(estimator_log);
  const double graph_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string sensor_out = slurp(sensor_log);
  const auto frames = std::distance(fs::directory_iterator(fs::path(clip_) / "mav0" / "cam0" / "data"), {});
  EXPECT_NE(sensor_out.find("replay summary: lossless, " + std::to_string(frames) + " frames"), std::string::npos)
      << sensor_out;
  EXPECT_NE(sensor_out.find("dropped 0,"), std::string::npos) << sensor_out;
  EXPECT_NE(sensor_out.find("ack timeouts 0"), std::string::npos) << sensor_out;

  // No shared memory between the sides: each had its own tmpfs on /dev/shm.
  struct stat host_shm {};
  ASSERT_EQ(stat("/dev/shm", &host_shm), 0);
  const long long sensor_dev = fileNumber((dir_ / "sensor.shm_dev").string());
  const long long estimator_dev = fileNumber((dir_ / "estimator.shm_dev").string());
  ASSERT_GT(sensor_dev, 0);
  ASSERT_GT(estimator_dev, 0);
  EXPECT_NE(sensor_dev, estimator_dev);
  EXPECT_NE(sensor_dev, static_cast<long long>(host_shm.st_dev));
  EXPECT_NE(estimator_dev, static_cast<long long>(host_shm.st_dev));
  // ... so the enhanced images reached the tracker through the veth.
  const long long rx = net_->counter(net_->estimator(), TwoHostNetwork::kEstimatorIf, "rx_bytes") - rx_before;
  const uint64_t payload = imagePayloadBytes(clip_);
  ASSERT_GT(payload, 0u);
  EXPECT_GE(rx, static_cast<long long>(payload)) << "the images did not cross the veth";

  const auto actual = readTum(got);
  ASSERT_EQ(actual.size(), expected.size()) << slurp(estimator_log);
  const TrajectoryDiff diff = comparePositions(expected, actual);
  ASSERT_TRUE(diff.missing_us.empty()) << "pose at t=" << diff.missing_us.front()
                                       << " us missing from the graph's trajectory";
  std::cout << "two namespaces (veth, UDPv4) vs lmsckf_run: " << diff.compared << " poses, max position difference "
            << diff.max_position_m * 1e3 << " mm; estimator veth received " << rx / 1e6 << " MB (images "
            << payload / 1e6 << " MB); graph " << graph_s << " s\n";
  EXPECT_LE(diff.max_position_m, 1e-3);
}

TEST_F(GraphTwoHosts, SecureGraphMatchesLmsckfRunAndPutsNoPlaintextOdometryOnTheVeth) {
  const std::string ref = (dir_ / "ref.tum").string();
  const std::string err = runReference(clip_, ref, (dir_ / "run.log").string());
  ASSERT_TRUE(err.empty()) << err;
  const auto expected = readTum(ref);
  ASSERT_GT(expected.size(), 10u) << "lmsckf_run produced too few poses to compare";
  const std::string keystore = (dir_ / "keystore").string(), ks_log = (dir_ / "keystore.log").string();
  ASSERT_EQ(runCommand({"bash", kSrc + "/tools/security/create_keystore.sh", keystore}, ks_log), 0) << slurp(ks_log);

  lmsckf::test::security::PacketCapture capture;
  const std::string why = capture.start(net_->estimator(), TwoHostNetwork::kEstimatorIf);
  ASSERT_TRUE(why.empty()) << why;
  // A planner on the sensor host: the odometry must cross the veth to reach it
  // (UDP only: its /dev/shm is not the sensor launcher's). In its own
  // launcher, restarted if its handshake with the backend stalls
  // (dds/peer_monitor.h); the replay waits for it too.
  const std::string remote_tum = (dir_ / "sensor_listener.tum").string();
  const std::string planner_graph = (dir_ / "sensor_listener.yaml").string();
  {
    std::ofstream y(planner_graph);
    y << "domain_id: 7\ntransport: udp\nkeystore: " << keystore
      << "\ncomponents:\n  - name: sensor_listener\n    exe: lmsckf_odom_listener\n"
         "    enclave: /lmsckf/odom_listener\n    restart: on-failure\n    args: [--tum, "
      << remote_tum << ", --count, \"" << expected.size() << "\", --quiet]\n";
  }
  Child remote = spawnCommand(TwoHostNetwork::inSide(net_->sensor(), (dir_ / "listener.shm_dev").string(),
                                                     {kBin + "/lmsckf_launch", planner_graph}),
                              (dir_ / "sensor_listener.log").string());
  const std::string got = (dir_ / "graph.tum").string();
  sides_.push_back(startSide(net_->estimator(), "estimator",
                             {"keystore=" + keystore, "calib=" + clip_, "tum=" + got,
                              "count=" + std::to_string(expected.size()), "max_wait_ms=1000"},
                             "two_hosts_secure.yaml"));
  sides_.push_back(
      startSide(net_->sensor(), "sensor",
                {"keystore=" + keystore, "dataset=" + clip_, "rate=lossless",
                 "wait_for=stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend,odom_listener,"
                 "sensor_listener"},
                "two_hosts_secure.yaml"));
  const std::string sensor_log = (dir_ / "sensor.log").string(), estimator_log = (dir_ / "estimator.log").string();
  EXPECT_EQ(reap(sides_[1], 150s), 0) << slurp(sensor_log);
  EXPECT_EQ(reap(sides_[0], 30s), 0) << slurp(estimator_log);
  stop(remote);  // it has normally exited after --count poses
  remote.pid = -1;
  capture.stop();
  const std::string sensor_out = slurp(sensor_log);
  EXPECT_NE(sensor_out.find("dropped 0,"), std::string::npos) << sensor_out;
  EXPECT_NE(sensor_out.find("ack timeouts 0"), std::string::npos) << sensor_out;

  const auto actual = readTum(got);
  ASSERT_EQ(actual.size(), expected.size()) << slurp(estimator_log);
  const TrajectoryDiff diff = comparePositions(expected, actual);
  ASSERT_TRUE(diff.missing_us.empty()) << "pose at t=" << diff.missing_us.front() << " us missing";
  EXPECT_LE(diff.max_position_m, 1e-3);
  // The odometry crossed the veth (to an authorized reader) ...
  const auto remote_poses = readTum(remote_tum);
  EXPECT_GT(remote_poses.size(), 0u) << slurp((dir_ / "sensor_listener.log").string());
  // ... and the capture saw the graph's traffic ...
  const uint64_t payload = imagePayloadBytes(clip_);
  EXPECT_GE(capture.bytes().size(), payload) << "the capture missed the images";
  // ... but none of it in plaintext: no position of the trajectory, no odometry
  // frame id "world" as CDR. (Topic names do appear: the permissions documents
  // travel in clear in the authentication handshake, as the standard has it.)
  std::vector<std::array<double, 3>> positions;
  for (const auto& [t_us, v] : expected) positions.push_back({v[0], v[1], v[2]});
  const auto distinctive = lmsckf::test::security::distinctivePositions(positions);
  ASSERT_GT(distinctive.size(), expected.size() / 2);
  const auto& b = capture.bytes();
  const auto hits = lmsckf::test::security::findPoseBytes(b, distinctive);
  EXPECT_TRUE(hits.empty()) << hits.size() << " pose values in plaintext, first at byte " << hits.front();
  EXPECT_FALSE(lmsckf::test::security::contains(b, lmsckf::test::security::cdrString("world")))
      << "an odometry header in plaintext";
  std::cout << "secure two namespaces vs lmsckf_run: " << diff.compared << " poses, max position difference "
            << diff.max_position_m * 1e3 << " mm; sensor-side listener got " << remote_poses.size()
            << " poses; veth capture " << capture.packets() << " packets (" << capture.udpPackets() << " UDP), "
            << b.size() / 1e6 << " MB, " << hits.size() << " of " << distinctive.size()
            << " distinctive positions found in it\n";
}

}  // namespace
