// dds/peer_monitor.h: stalled() names discovered, unauthenticated peers (the
// events fed by hand); with LMSCKF_DDS_TRACE a participant names the remote
// participants and endpoints it discovers, without it prints nothing (two
// participants in this process, shared memory only).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>

#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/peer_monitor.h"
#include "dds/qos.h"
#include "shm_only.h"

namespace lmsckf::dds {
namespace {

using namespace std::chrono_literals;

ParticipantConfig shmOnly(const std::string& name) {
  return shmOnlyConfig(name, 17);
}

/// What the traced participant `watcher` printed while `peer` published
/// `topic` to it. Both are gone when this returns, so every discovery
/// callback has finished.
std::string traceOfOneMatch(const std::string& topic) {
  testing::internal::CaptureStderr();
  {
    auto watcher = std::make_unique<Participant>(shmOnly("trace_watcher"));
    Participant peer(shmOnly("trace_peer"));
    Writer<sensor_msgs::msg::Imu> w(peer, topic, StreamQos::sensor(true, 10));
    Reader<sensor_msgs::msg::Imu> r(*watcher, topic, StreamQos::sensor(true, 10),
                                    [](const sensor_msgs::msg::Imu&, const fdds::SampleInfo&) {});
    EXPECT_TRUE(r.waitForMatched(1, 10s));
    EXPECT_TRUE(w.waitForMatched(1, 10s));
  }
  return testing::internal::GetCapturedStderr();
}

namespace rtps = eprosima::fastrtps::rtps;

/// Fast DDS' discovery event refers to the proxy data: keep both together.
struct Discovery {
  Discovery(const std::string& name, uint8_t id, bool secure = true)
      : data(rtps::RTPSParticipantAllocationAttributes()) {
    data.m_participantName = name;
    data.m_guid.guidPrefix.value[0] = id;
    if (secure) data.identity_token_.class_id("DDS:Auth:PKI-DH:1.0");
  }
  rtps::ParticipantDiscoveryInfo with(rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS status) const {
    rtps::ParticipantDiscoveryInfo info(data);
    info.status = status;
    return info;
  }
  rtps::ParticipantProxyData data;
};

rtps::ParticipantAuthenticationInfo authentication(uint8_t id, bool ok) {
  rtps::ParticipantAuthenticationInfo info;
  info.guid.guidPrefix.value[0] = id;
  info.status = ok ? rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT
                   : rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT;
  return info;
}

TEST(PeerMonitor, StalledNamesDiscoveredPeersNotAuthenticatedOnlyAfterTheDelay) {
  PeerMonitor m("me", false);
  using R = rtps::ParticipantDiscoveryInfo;
  const Discovery backend("msckf_backend", 1), tracker("feature_tracker", 2), replay("replay", 3);
  m.on_participant_discovery(nullptr, backend.with(R::DISCOVERED_PARTICIPANT));
  m.on_participant_discovery(nullptr, tracker.with(R::DISCOVERED_PARTICIPANT));
  m.on_participant_discovery(nullptr, replay.with(R::DISCOVERED_PARTICIPANT));
  const Discovery outsider("outsider", 4, false);  // no DDS-Security: no handshake to wait for
  m.on_participant_discovery(nullptr, outsider.with(R::DISCOVERED_PARTICIPANT));
  m.onParticipantAuthentication(nullptr, authentication(2, true));
  EXPECT_TRUE(m.stalled(std::chrono::hours(1)).empty());  // not old enough
  EXPECT_EQ(m.stalled(std::chrono::seconds(0)), (std::vector<std::string>{"msckf_backend", "replay"}));
  // A peer that left is forgotten; a refused one will not change its mind.
  m.on_participant_discovery(nullptr, backend.with(R::REMOVED_PARTICIPANT));
  EXPECT_EQ(m.stalled(std::chrono::seconds(0)), (std::vector<std::string>{"replay"}));
  m.onParticipantAuthentication(nullptr, authentication(3, false));
  EXPECT_TRUE(m.stalled(std::chrono::seconds(0)).empty());
}

TEST(PeerMonitor, WithoutAKeystoreAParticipantNeverReportsAStall) {
  Participant p(shmOnly("plain"));
  EXPECT_TRUE(p.stalledHandshakes().empty());
}

TEST(PeerMonitor, TraceNamesTheRemoteParticipantAndItsWriterWhenEnabled) {
  const std::string topic = "rt/trace_test_" + std::to_string(getpid());
  ASSERT_EQ(setenv("LMSCKF_DDS_TRACE", "1", 1), 0);
  const std::string out = traceOfOneMatch(topic);
  unsetenv("LMSCKF_DDS_TRACE");
  EXPECT_NE(out.find("trace_watcher: participant trace_peer "), std::string::npos) << out;
  EXPECT_NE(out.find(" discovered"), std::string::npos) << out;
  EXPECT_NE(out.find("trace_watcher: writer of " + topic + " in "), std::string::npos) << out;
  EXPECT_NE(out.find("trace_peer: reader of " + topic + " in "), std::string::npos) << out;
  // Its own endpoints are not reported as remote.
  EXPECT_EQ(out.find("trace_watcher: reader of " + topic), std::string::npos) << out;
}

TEST(PeerMonitor, TraceSilentWithoutTheVariableOrWithZero) {
  const std::string topic = "rt/trace_quiet_" + std::to_string(getpid());
  unsetenv("LMSCKF_DDS_TRACE");
  EXPECT_EQ(traceOfOneMatch(topic).find("dds-trace"), std::string::npos);
  ASSERT_EQ(setenv("LMSCKF_DDS_TRACE", "0", 1), 0);
  EXPECT_EQ(traceOfOneMatch(topic).find("dds-trace"), std::string::npos);
  unsetenv("LMSCKF_DDS_TRACE");
}

}  // namespace
}  // namespace lmsckf::dds
