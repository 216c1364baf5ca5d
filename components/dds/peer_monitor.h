#pragma once
// What one participant knows of its peers: which remote participants it
// discovered, lost and authenticated (DDS-Security), and which remote readers
// and writers it learnt of. Installed on every Participant (dds/participant.h).
// Two uses:
// - a trace for "why do these processes not match": LMSCKF_DDS_TRACE=1 in the
//   environment prints every event to stderr ("dds-trace <t> <name>: ...");
// - stalled DDS-Security handshakes: Fast DDS 2.9 (Debian 12) occasionally
//   leaves a pair of participants that discovered each other at the same
//   moment unauthenticated for good while it resends the handshake (measured:
//   docs/dds.md, "Handshake stalls"); stalled() names such peers so that a
//   component that is not ready can give up and be started again.
#include <chrono>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace lmsckf::dds {

class PeerMonitor : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using Clock = std::chrono::steady_clock;
  /// True when LMSCKF_DDS_TRACE is set to anything but "" or "0".
  static bool traceRequestedByEnvironment();
  /// `name`: this participant's name, in trace lines; `trace`: print events.
  PeerMonitor(std::string name, bool trace) : name_(std::move(name)), trace_(trace) {}

  /// Names (or GUID prefixes) of remote secure participants discovered at
  /// least `older_than` ago, still present, neither authenticated nor refused
  /// (a refused identity stays refused; a participant without DDS-Security
  /// has no handshake). Meaningful only with DDS-Security on.
  std::vector<std::string> stalled(Clock::duration older_than) const;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* p,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
#if HAVE_SECURITY
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* p,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
#endif
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* p,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* p,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  /// One trace line ("dds-trace <t> <name>: <line>" on stderr) when tracing is on.
  void print(const std::string& line) const;

 private:
  struct Peer {
    std::string name;
    Clock::time_point discovered;
    bool authenticated = false;
    bool refused = false;
  };
  std::string name_;
  bool trace_;
  mutable std::mutex m_;
  std::map<std::string, Peer> peers_;  ///< by GUID prefix; removed peers erased
};

}  // namespace lmsckf::dds
