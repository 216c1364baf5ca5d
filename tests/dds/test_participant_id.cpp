// dds/participant_id.h: the participant id that keeps a restarted process off a
// dead process's shared-memory ports, on a scratch directory standing in for
// /dev/shm (fake Fast DDS lock files).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "dds/participant_id.h"

namespace {

namespace fs = std::filesystem;
using lmsckf::dds::ShmParticipantId;

class ShmParticipantIdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lmsckf_participant_id_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void lockFile(uint32_t port) { std::ofstream(dir_ / ("fastrtps_port" + std::to_string(port) + "_el")); }
  fs::path dir_;
  eprosima::fastrtps::rtps::PortParameters ports_;  // Fast DDS defaults: 7400, 250, 2, d1 10, d3 11
};

TEST_F(ShmParticipantIdTest, TakesTheLowestIdWhosePortsHaveNoLockFile) {
  {
    ShmParticipantId first(0, ports_, dir_.string());
    EXPECT_EQ(first.id(), 0);
    EXPECT_EQ(first.metatrafficPort(), 7410u);
    EXPECT_EQ(first.userPort(), 7411u);
  }
  lockFile(7410);  // id 0 in use (or dead: a zombie's lock file stays)
  lockFile(7413);  // id 1's user port
  {
    // One at a time: a second object blocks on the host lock until the first is gone.
    ShmParticipantId id(0, ports_, dir_.string());
    EXPECT_EQ(id.id(), 2);
    EXPECT_EQ(id.metatrafficPort(), 7414u);
    EXPECT_EQ(id.userPort(), 7415u);
  }
  // Domain 7: ports from 7400 + 7 * 250 = 9150; the domain-0 files do not matter.
  ShmParticipantId other_domain(7, ports_, dir_.string());
  EXPECT_EQ(other_domain.id(), 0);
  EXPECT_EQ(other_domain.metatrafficPort(), 9160u);
}

TEST_F(ShmParticipantIdTest, GivesUpWhenEveryIdBelowPort65536IsTaken) {
  // Domain 232: ports from 65400; id 62 has user port 65535, the last one.
  for (uint32_t id = 0; id < 62; ++id) lockFile(65410 + 2 * id);
  EXPECT_EQ(ShmParticipantId(232, ports_, dir_.string()).id(), 62);
  lockFile(65534);
  EXPECT_EQ(ShmParticipantId(232, ports_, dir_.string()).id(), -1);
  // Domain 0 stays in its band of 250 ports: ids 0..119.
  for (uint32_t id = 0; id < 119; ++id) lockFile(7410 + 2 * id);
  EXPECT_EQ(ShmParticipantId(0, ports_, dir_.string()).id(), 119);
  lockFile(7410 + 2 * 119);
  EXPECT_EQ(ShmParticipantId(0, ports_, dir_.string()).id(), -1);
}

TEST_F(ShmParticipantIdTest, HoldsTheHostLockUntilDestroyed) {
  const std::string lock = (dir_ / "lmsckf_participant_ids.lock").string();
  auto lockedElsewhere = [&] {
    const int fd = ::open(lock.c_str(), O_RDONLY);
    EXPECT_GE(fd, 0);
    const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
    ::close(fd);
    return locked;
  };
  {
    ShmParticipantId id(0, ports_, dir_.string());
    EXPECT_TRUE(lockedElsewhere());
  }
  EXPECT_FALSE(lockedElsewhere());
}

TEST_F(ShmParticipantIdTest, NoSharedMemoryDirectoryLeavesTheChoiceToFastDds) {
  ShmParticipantId id(0, ports_, (dir_ / "missing").string());
  EXPECT_EQ(id.id(), -1);
  EXPECT_EQ(id.metatrafficPort(), 0u);
}

}  // namespace
