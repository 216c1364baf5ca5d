#include "dds/participant.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <stdexcept>

#include "common/error.h"
#include "dds/participant_id.h"
#include "dds/security.h"

namespace lmsckf::dds {

TransportMode parseTransportMode(const std::string& s) {
  if (s == "shm+udp" || s == "default") return TransportMode::kShmAndUdp;
  if (s == "udp") return TransportMode::kUdpOnly;
  if (s == "shm") return TransportMode::kShmOnly;
  throw InputError("transport", "unknown transport '" + s + "' (expected shm+udp, udp or shm)");
}

std::string toString(TransportMode m) {
  switch (m) {
    case TransportMode::kShmAndUdp:
      return "shm+udp";
    case TransportMode::kUdpOnly:
      return "udp";
    case TransportMode::kShmOnly:
      return "shm";
  }
  return "?";
}

ParticipantConfig ParticipantConfig::fromYaml(const ConfigNode& node) {
  ParticipantConfig c;
  node.readInRange("domain_id", c.domain_id, 0, 232);
  node.read("name", c.name);
  std::string transport = toString(c.transport);
  node.readChoice("transport", transport, {"shm+udp", "udp", "shm"});
  c.transport = parseTransportMode(transport);
  node.readInRange("shm_segment_bytes", c.shm_segment_bytes, 1u << 16, 1u << 30);
  node.readInRange("udp_buffer_bytes", c.udp_buffer_bytes, 1u << 16, 1u << 30);
  node.read("profile_file", c.profile_file);
  node.read("profile_name", c.profile_name);
  node.read("initial_peers", c.initial_peers);
  node.read("keystore", c.keystore);
  node.read("enclave", c.enclave);
  node.readInRange("handshake_stall_s", c.handshake_stall_s, 0.0, 3600.0);
  node.finish();
  return c;
}

namespace {

fdds::DomainParticipantQos measuredQos(const ParticipantConfig& c) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(c.name);
  qos.transport().use_builtin_transports = false;
  if (c.transport != TransportMode::kUdpOnly) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(c.shm_segment_bytes);
    // A message may be as large as the segment (no fragmentation on SHM).
    shm->maxMessageSize = c.shm_segment_bytes;
    qos.transport().user_transports.push_back(shm);
  }
  if (c.transport != TransportMode::kShmOnly) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = c.udp_buffer_bytes;
    udp->receiveBufferSize = c.udp_buffer_bytes;
    qos.transport().user_transports.push_back(udp);
    qos.transport().send_socket_buffer_size = c.udp_buffer_bytes;
    qos.transport().listen_socket_buffer_size = c.udp_buffer_bytes;
  }
  for (const std::string& peer : c.initial_peers) {
    eprosima::fastrtps::rtps::Locator_t loc;
    if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, peer))
      throw InputError("initial_peers", "not an IPv4 address: '" + peer + "'");
    loc.kind = LOCATOR_KIND_UDPv4;
    loc.port = 0;  // the standard discovery ports of the domain
    qos.wire_protocol().builtin.initialPeersList.push_back(loc);
  }
  return qos;
}

}  // namespace

Participant::Participant(const ParticipantConfig& config) : config_(config) {
  if (config.domain_id < 0 || config.domain_id > 232)
    throw InputError("domain_id", "must be in [0, 232], got " + std::to_string(config.domain_id));
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!config.profile_file.empty()) {
    if (factory->load_XML_profiles_file(config.profile_file) != ReturnCode_t::RETCODE_OK)
      throw InputError(config.profile_file, "Fast DDS could not load this XML profiles file");
  }
  // Without this, get_default_participant_qos() ignores
  // FASTRTPS_DEFAULT_PROFILES_FILE (measured, see fastdds.md).
  factory->load_profiles();
  // Discovery callbacks ignore the status mask; none() keeps every entity
  // status with the entity's own listener.
  monitor_ = std::make_unique<PeerMonitor>(config.name, PeerMonitor::traceRequestedByEnvironment());
  // The trace includes Fast DDS' own warnings (a shared-memory segment that overflows, a port found dead).
  if (PeerMonitor::traceRequestedByEnvironment()) fdds::Log::SetVerbosity(fdds::Log::Warning);
  fdds::DomainParticipantListener* listener = monitor_.get();
  const bool xml = !config.profile_file.empty() || std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE") != nullptr;
  if (xml) {
    if (!config.keystore.empty())
      throw InputError("keystore",
                       "DDS-Security from a keystore cannot be combined with a Fast DDS XML profile "
                       "(put the dds.sec.* properties into the XML instead)");
    // The XML owns ports and ids: no ShmParticipantId (dds/participant_id.h).
    participant_ = config.profile_name.empty()
                       ? factory->create_participant(config.domain_id, factory->get_default_participant_qos(), listener,
                                                     fdds::StatusMask::none())
                       : factory->create_participant_with_profile(config.domain_id, config.profile_name, listener,
                                                                  fdds::StatusMask::none());
  } else {
    fdds::DomainParticipantQos qos = measuredQos(config);
    std::string enclave_dir;
    if (!config.keystore.empty()) {
      // Every file checked first: a bad one is refused here, by name.
      const SecurityEnclave enclave = SecurityEnclave::inKeystore(config.keystore, config.enclave);
      validateEnclave(enclave);
      addSecurityProperties(enclave, qos);
      enclave_dir = enclave.dir;
    }
    // Shared memory: an id whose ports no process (alive or dead) holds, so that a
    // process started again after a crash gets fresh ports. Held until created.
    std::unique_ptr<ShmParticipantId> id;
    if (config.transport != TransportMode::kUdpOnly) {
      id = std::make_unique<ShmParticipantId>(config.domain_id, qos.wire_protocol().port);
      qos.wire_protocol().participant_id = id->id();
      monitor_->print(id->id() < 0 ? std::string("participant id chosen by Fast DDS (no free shared-memory port found)")
                                   : "participant id " + std::to_string(id->id()) + ", shared-memory ports " +
                                         std::to_string(id->metatrafficPort()) + " (discovery) and " +
                                         std::to_string(id->userPort()) + " (data)");
    }
    participant_ = factory->create_participant(config.domain_id, qos, listener, fdds::StatusMask::none());
    if (participant_ == nullptr && !enclave_dir.empty())
      throw std::runtime_error("Fast DDS refused the DDS-Security configuration of enclave " + enclave_dir +
                               " on domain " + std::to_string(config.domain_id) + " (its log above says why)");
  }
  if (participant_ == nullptr)
    throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(config.domain_id));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw std::runtime_error("cannot create DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

fdds::Topic* Participant::topic(const std::string& dds_name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register DDS type " + type.get_type_name());
  }
  if (auto* desc = participant_->lookup_topicdescription(dds_name)) {
    if (desc->get_type_name() != type.get_type_name())
      throw std::runtime_error("topic " + dds_name + " already exists with type " + desc->get_type_name());
    return dynamic_cast<fdds::Topic*>(desc);
  }
  fdds::Topic* t = participant_->create_topic(dds_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("cannot create DDS topic " + dds_name);
  return t;
}

std::vector<std::string> Participant::stalledHandshakes() const {
  if (config_.keystore.empty() || config_.handshake_stall_s <= 0.0) return {};
  return monitor_->stalled(std::chrono::duration_cast<PeerMonitor::Clock::duration>(
      std::chrono::duration<double>(config_.handshake_stall_s)));
}

}  // namespace lmsckf::dds
