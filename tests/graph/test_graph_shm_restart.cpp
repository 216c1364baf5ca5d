// A process killed with kill -9 and started again must receive over shared
// memory from a process that outlived it (docs/reliability.md, "Restarts over
// shared memory"). The reader peer (shm_restart_peer.cpp) is killed while its
// shared-memory data listener is busy, the way a component is killed while it
// processes a message; its successor must then get the writer's transient-local
// sample. Fast DDS 2.9 alone fails this: the successor takes over the dead
// process's port and removes its segment, while the surviving writer keeps
// pushing into the old one, which nothing reads any more (dds/participant_id.h).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>

#include "dds/endpoint.h"
#include "dds/messages.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "graph/graph_test_support.h"

namespace {

using namespace lmsckf::test::graph;
using namespace std::chrono_literals;
namespace ldds = lmsckf::dds;
using Status = lmsckf_msgs::msg::ComponentStatus;

/// The peer's answers ("got:<calib>:gen<n>", "blocking:gen<n>").
class Answers {
 public:
  explicit Answers(ldds::Participant& p, const std::string& prefix)
      : reader_(p, ldds::rosTopic(prefix + "/ack"), ldds::StreamQos::estimate(10),
                [this](const Status& s, const ldds::fdds::SampleInfo&) {
                  std::lock_guard<std::mutex> lock(m_);
                  seen_.insert(s.state());
                  cv_.notify_all();
                }) {}
  bool waitFor(const std::string& answer, std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return seen_.count(answer) > 0; });
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::set<std::string> seen_;
  ldds::Reader<Status> reader_;
};

TEST(GraphShmRestart, ReaderKilledWhileBusyAndStartedAgainGetsTheTransientLocalSample) {
  const std::string peer = "lmsckf_test_shm_restart_peer";
  if (!fs::exists(kBin + "/" + peer)) GTEST_SKIP() << peer << " not built";
  const fs::path dir = fs::temp_directory_path() / ("lmsckf_graph_shm_restart_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string domain = std::to_string(1 + (getpid() + 53) % 232);
  const std::string prefix = "/shm_restart_" + std::to_string(getpid());
  ldds::ParticipantConfig pc;
  pc.domain_id = std::stoi(domain);
  pc.transport = ldds::TransportMode::kShmOnly;
  pc.name = "shm_restart_test";
  ldds::Participant participant(pc);
  ldds::Writer<Status> calib(participant, ldds::rosTopic(prefix + "/calib"), ldds::StreamQos::estimate(1));
  ldds::Writer<Status> block(participant, ldds::rosTopic(prefix + "/block"), ldds::StreamQos::sensor(true, 1));
  Answers answers(participant, prefix);
  Status sample;
  sample.name("shm_restart_test");
  sample.state("calibration");
  sample.alive(true);
  ASSERT_TRUE(calib.write(sample));  // before any reader: only transient local brings it

  const std::string log1 = (dir / "peer1.log").string(), log2 = (dir / "peer2.log").string();
  Child first = spawn(peer, {domain, prefix, "1"}, log1);
  ASSERT_TRUE(answers.waitFor("got:calibration:gen1", 30s)) << slurp(log1);
  ASSERT_TRUE(block.waitForMatched(1, 10s));
  ASSERT_TRUE(block.write(sample));
  ASSERT_TRUE(answers.waitFor("blocking:gen1", 30s)) << slurp(log1);
  kill(first.pid, SIGKILL);
  EXPECT_EQ(reap(first, 10s), -1);

  Child second = spawn(peer, {domain, prefix, "2"}, log2);
  const bool got = answers.waitFor("got:calibration:gen2", 30s);
  stop(second);
  // The peer's log says whether its reader had matched the writer (discovery worked, data did not arrive).
  EXPECT_TRUE(got) << "the restarted reader never received the transient-local sample:\n" << slurp(log2);
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
