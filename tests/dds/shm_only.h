#pragma once
// Participants of one test process on a domain of its own (from the pid and a
// per-file salt), shared memory only: nothing leaves the host.
#include <unistd.h>

#include <string>

#include "dds/participant.h"

namespace lmsckf::dds {

inline ParticipantConfig shmOnlyConfig(const std::string& name, int salt) {
  ParticipantConfig pc;
  pc.domain_id = 1 + static_cast<int>((getpid() + salt) % 232);
  pc.transport = TransportMode::kShmOnly;
  pc.name = name;
  return pc;
}

}  // namespace lmsckf::dds
