#pragma once
// The Fast DDS participant id of this process, chosen so that a process started
// again after a crash does not take over the dead process's shared-memory ports.
//
// Why: Fast DDS 2.9 (Debian 12) numbers participants per process, so every
// process asks for id 0 and moves on to the next port until it can open one.
// A port whose owner died is a "zombie" (its `_el` lock file exists but is not
// locked): the next process takes it over, removes its segment and creates a
// new one under the same name. A surviving writer that had the old segment open
// keeps pushing into it and never looks at the name again unless its watchdog
// marked the old port broken, which it does only for a listener that died
// while *waiting* (SharedMemGlobal.hpp: WatchTask checks waiting listeners
// only). A process killed while its listener processed a message therefore
// leaves every survivor writing into a segment nothing reads: the restarted
// process matches but receives nothing from them (eProsima/Fast-DDS issue
// #5053; PR #4728 marks the old port broken instead, not in 2.9).
// Choosing an id whose ports have no lock file at all avoids the takeover: the
// new process gets fresh ports and the survivors open them by name.
#include <fastdds/rtps/common/PortParameters.h>

#include <cstdint>
#include <string>

namespace lmsckf::dds {

/// Chooses a participant id whose shared-memory unicast ports are unused, and
/// holds a host-wide lock so that processes starting together choose one at a
/// time (also threads of one process: a second object blocks until the first is
/// destroyed). Keep the object alive until the participant is created: the ports'
/// lock files, which Fast DDS creates then, mark the id taken for the next one.
/// One object per participant creation.
class ShmParticipantId {
 public:
  /// Blocks until `<shm_dir>/lmsckf_participant_ids.lock` is locked, then takes
  /// the lowest id whose metatraffic and user unicast ports in `domain_id`
  /// (port arithmetic of `ports`) have no `<shm_dir>/fastrtps_port<N>_el` file,
  /// up to the last id whose ports stay in the domain's port band and below
  /// 65536. id() is -1 (Fast DDS chooses, as without this class) when none is
  /// free or the lock file cannot be opened (no shared-memory directory).
  ShmParticipantId(int domain_id, const eprosima::fastrtps::rtps::PortParameters& ports,
                   const std::string& shm_dir = "/dev/shm");
  ~ShmParticipantId();
  ShmParticipantId(const ShmParticipantId&) = delete;
  ShmParticipantId& operator=(const ShmParticipantId&) = delete;

  int id() const { return id_; }
  /// The chosen id's metatraffic and user unicast ports (0 when id() is -1).
  uint32_t metatrafficPort() const { return metatraffic_port_; }
  uint32_t userPort() const { return user_port_; }

 private:
  int lock_fd_ = -1;
  int id_ = -1;
  uint32_t metatraffic_port_ = 0;
  uint32_t user_port_ = 0;
};

}  // namespace lmsckf::dds
