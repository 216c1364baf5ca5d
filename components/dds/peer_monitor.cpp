#include "dds/peer_monitor.h"

#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <sstream>

namespace lmsckf::dds {

namespace rtps = eprosima::fastrtps::rtps;

namespace {
std::string prefixOf(const rtps::GUID_t& guid) {
  std::ostringstream s;
  s << guid.guidPrefix;
  return s.str();
}
}  // namespace

bool PeerMonitor::traceRequestedByEnvironment() {
  const char* v = std::getenv("LMSCKF_DDS_TRACE");
  return v != nullptr && *v != '\0' && std::string(v) != "0";
}

std::vector<std::string> PeerMonitor::stalled(Clock::duration older_than) const {
  const Clock::time_point now = Clock::now();
  std::vector<std::string> out;
  std::lock_guard<std::mutex> lock(m_);
  for (const auto& [prefix, peer] : peers_)
    if (!peer.authenticated && !peer.refused && now - peer.discovered >= older_than)
      out.push_back(peer.name.empty() ? prefix : peer.name);
  return out;
}

void PeerMonitor::print(const std::string& line) const {
  if (!trace_) return;
  const double t_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  // One fprintf per line: lines of concurrent callbacks do not interleave.
  std::fprintf(stderr, "dds-trace %.3f %s: %s\n", t_s, name_.c_str(), line.c_str());
}

void PeerMonitor::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                           rtps::ParticipantDiscoveryInfo&& info) {
  const std::string prefix = prefixOf(info.info.m_guid);
  const std::string name = info.info.m_participantName.to_string();
  const char* what = "changed";
  {
    std::lock_guard<std::mutex> lock(m_);
    switch (info.status) {
      case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT: {
        what = "discovered";
#if HAVE_SECURITY
        // A participant without DDS-Security starts no handshake: never "stalled".
        if (info.info.identity_token_.is_nil()) {
          what = "discovered (no DDS-Security)";
          break;
        }
#endif
        Peer& p = peers_[prefix];
        p.name = name;
        p.discovered = Clock::now();
        break;
      }
      case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT:
        what = "changed";
        break;
      case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
        what = "removed";
        peers_.erase(prefix);
        break;
      case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
        what = "dropped (lease expired)";
        peers_.erase(prefix);
        break;
    }
  }
  print("participant " + name + " " + prefix + " " + what);
}

#if HAVE_SECURITY
void PeerMonitor::onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                              rtps::ParticipantAuthenticationInfo&& info) {
  const std::string prefix = prefixOf(info.guid);
  const bool ok = info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
  std::string name;
  {
    std::lock_guard<std::mutex> lock(m_);
    // Normally reported after the discovery; an earlier report still counts.
    Peer& p = peers_[prefix];
    if (p.discovered == Clock::time_point{}) p.discovered = Clock::now();
    p.authenticated = ok;
    p.refused = !ok;
    name = p.name;
  }
  print("participant " + (name.empty() ? prefix : name + " " + prefix) +
        (ok ? " authenticated" : " REFUSED authentication"));
}
#endif

void PeerMonitor::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* p,
                                          rtps::ReaderDiscoveryInfo&& info) {
  if (!trace_ || info.info.guid().guidPrefix == p->guid().guidPrefix) return;
  const char* what = info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER ? "discovered"
                     : info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER  ? "removed"
                                                                                 : "changed";
  print(std::string("reader of ") + info.info.topicName().to_string() + " in " + prefixOf(info.info.guid()) + " " +
        what);
}

void PeerMonitor::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* p,
                                         rtps::WriterDiscoveryInfo&& info) {
  if (!trace_ || info.info.guid().guidPrefix == p->guid().guidPrefix) return;
  const char* what = info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER ? "discovered"
                     : info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER  ? "removed"
                                                                                 : "changed";
  print(std::string("writer of ") + info.info.topicName().to_string() + " in " + prefixOf(info.info.guid()) + " " +
        what);
}

}  // namespace lmsckf::dds
