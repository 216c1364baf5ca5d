#include "dds/participant_id.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>

namespace lmsckf::dds {

namespace {

/// Fast DDS' shared-memory domain name ("fastrtps", SharedMemTransport.cpp) and
/// the exclusive (unicast) port lock file it keeps while a process listens.
std::string portLockFile(const std::string& shm_dir, uint32_t port) {
  return shm_dir + "/fastrtps_port" + std::to_string(port) + "_el";
}

}  // namespace

ShmParticipantId::ShmParticipantId(int domain_id, const eprosima::fastrtps::rtps::PortParameters& ports,
                                   const std::string& shm_dir) {
  const std::string lock_file = shm_dir + "/lmsckf_participant_ids.lock";
  // O_RDONLY: flock needs no write access, so processes of other users share the file.
  lock_fd_ = ::open(lock_file.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0666);
  if (lock_fd_ < 0) return;
  while (::flock(lock_fd_, LOCK_EX) != 0) {
    if (errno != EINTR) {
      ::close(lock_fd_);
      lock_fd_ = -1;
      return;
    }
  }
  const uint32_t domain_base =
      uint32_t{ports.portBase} + uint32_t{ports.domainIDGain} * static_cast<uint32_t>(domain_id);
  const uint32_t offset = std::max(ports.offsetd1, ports.offsetd3);
  const uint32_t gain = std::max<uint32_t>(ports.participantIDGain, 1);
  // Stay in this domain's band of ports (the next domain starts domainIDGain
  // higher) and below 65536 (Fast DDS exits the process beyond it).
  const uint32_t in_band = ports.domainIDGain > offset ? (ports.domainIDGain - offset - 1) / gain : 0;
  const uint32_t below_limit = domain_base + offset <= 65535 ? (65535 - domain_base - offset) / gain : 0;
  const uint32_t last = std::min(in_band, below_limit);
  for (uint32_t id = 0; id <= last; ++id) {
    const uint32_t meta = domain_base + ports.offsetd1 + gain * id;
    const uint32_t user = domain_base + ports.offsetd3 + gain * id;
    std::error_code ec;
    if (std::filesystem::exists(portLockFile(shm_dir, meta), ec) || ec) continue;
    if (std::filesystem::exists(portLockFile(shm_dir, user), ec) || ec) continue;
    id_ = static_cast<int>(id);
    metatraffic_port_ = meta;
    user_port_ = user;
    return;
  }
}

ShmParticipantId::~ShmParticipantId() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

}  // namespace lmsckf::dds
