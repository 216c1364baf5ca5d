#pragma once
// One DomainParticipant per process, with the transports measured in
// /work/shared/notes/fastdds.md: the built-in transports replaced by shared
// memory with a segment large enough for a stereo pair (the default 512 KB
// segment is smaller than one 752x480 image pair and made p99 latency
// ~80 ms) plus UDPv4 with 4 MiB socket buffers (cross-host traffic).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/config.h"
#include "dds/peer_monitor.h"

namespace lmsckf::dds {

namespace fdds = eprosima::fastdds::dds;

enum class TransportMode {
  kShmAndUdp,  ///< default: shared memory on this host, UDPv4 across hosts
  kUdpOnly,    ///< e.g. processes in different network namespaces/containers
  kShmOnly,    ///< tests: nothing leaves the host
};
TransportMode parseTransportMode(const std::string& s);  ///< "shm+udp" | "udp" | "shm"
std::string toString(TransportMode m);

/// Shared-memory segment of a participant that publishes images (replay, enhancer). A reader
/// killed with kill -9 keeps the buffers its writers pushed to its port referenced: nobody pops
/// them, and Fast DDS 2.9 frees such a buffer only when the segment is full. An 8 MiB segment
/// (22 images of 752x480) fills within seconds of the kill; from then on, allocations for images
/// can fail for good (free bytes enough, no block large enough) and the restarted reader gets no
/// more frames (measured: docs/reliability.md, "Frames stop after a kill: the writer's segment").
inline constexpr uint32_t kImageShmSegmentBytes = 64u << 20;

struct ParticipantConfig {
  int domain_id = 0;  ///< 0..232 with the default UDP port mapping
  std::string name = "lmsckf";
  TransportMode transport = TransportMode::kShmAndUdp;
  uint32_t shm_segment_bytes = 8u << 20;  ///< > one stereo pair incl. fragments
  uint32_t udp_buffer_bytes = 4u << 20;   ///< this host's rmem_max; raise the sysctl for more
  /// Fast DDS XML profiles file; when set (or FASTRTPS_DEFAULT_PROFILES_FILE
  /// is), the participant QoS comes from the XML (its default profile, or
  /// `profile_name`) instead of the transport settings above.
  std::string profile_file;
  std::string profile_name;
  /// Unicast discovery peers (IPv4 addresses) in addition to multicast.
  std::vector<std::string> initial_peers;
  /// DDS-Security (dds/security.h): an SROS2-layout keystore and this
  /// participant's enclave in it ("/lmsckf/replay"); "" keystore = off.
  std::string keystore;
  std::string enclave;
  /// With a keystore: a component that is not ready while a peer it
  /// discovered stayed unauthenticated this long gives up and exits (the
  /// launcher starts it again): dds/peer_monitor.h. 0 = wait for ever.
  double handshake_stall_s = 15.0;

  /// Keys: domain_id, name, transport, shm_segment_bytes, udp_buffer_bytes,
  /// profile_file, profile_name, initial_peers, keystore, enclave,
  /// handshake_stall_s.
  static ParticipantConfig fromYaml(const ConfigNode& node);
};

/// Owns the participant, one publisher and one subscriber, the registered
/// types and topics. Readers/writers must be destroyed before it.
class Participant {
 public:
  explicit Participant(const ParticipantConfig& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  const ParticipantConfig& config() const { return config_; }
  /// Finds or creates the DDS topic `dds_name` (already "rt/..."), registering
  /// the type on first use. Throws std::runtime_error on failure.
  fdds::Topic* topic(const std::string& dds_name, fdds::TypeSupport type);
  /// With DDS-Security on: peers discovered `handshake_stall_s` ago or more
  /// and still not authenticated (empty without a keystore or with 0).
  std::vector<std::string> stalledHandshakes() const;

 private:
  ParticipantConfig config_;
  std::unique_ptr<PeerMonitor> monitor_;  ///< outlives participant_
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
};

}  // namespace lmsckf::dds
