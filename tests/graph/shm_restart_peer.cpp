// Reader side of GraphShmRestart (test_graph_shm_restart.cpp):
//   lmsckf_test_shm_restart_peer DOMAIN PREFIX GENERATION
// Over shared memory only: reads PREFIX/calib (reliable, transient local) and
// answers on PREFIX/ack with "got:<calib state>:gen<GENERATION>". A sample on
// PREFIX/block parks the thread that delivers it (Fast DDS' shared-memory
// listener of this process's data port) after answering "blocking:gen<N>", so
// that a kill -9 finds that listener busy, not waiting, as a component killed
// while it processes a message. Exits by itself after 120 s (a leak guard).
#include <signal.h>
#include <time.h>

#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <string>

#include "dds/endpoint.h"
#include "dds/messages.h"
#include "dds/participant.h"
#include "dds/topics.h"

int main(int argc, char** argv) {
  namespace dds = lmsckf::dds;
  using Status = lmsckf_msgs::msg::ComponentStatus;
  if (argc != 4) {
    std::cerr << "usage: lmsckf_test_shm_restart_peer DOMAIN PREFIX GENERATION\n";
    return 2;
  }
  // Signals are taken by sigtimedwait below, not by a handler.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  try {
    dds::ParticipantConfig pc;
    pc.domain_id = std::stoi(argv[1]);
    pc.transport = dds::TransportMode::kShmOnly;
    pc.name = "shm_restart_peer";
    const std::string prefix = argv[2];
    const std::string gen = std::string("gen") + argv[3];

    dds::Participant participant(pc);
    dds::Writer<Status> ack(participant, dds::rosTopic(prefix + "/ack"), dds::StreamQos::estimate(10));
    auto answer = [&](const std::string& what) {
      Status s;
      s.name("shm_restart_peer");
      s.state(what + ":" + gen);
      s.alive(true);
      ack.write(s);
    };
    dds::Reader<Status> calib(participant, dds::rosTopic(prefix + "/calib"), dds::StreamQos::estimate(1),
                              [&](const Status& s, const dds::fdds::SampleInfo&) { answer("got:" + s.state()); });
    std::mutex m;
    std::condition_variable never;
    dds::Reader<Status> block(participant, dds::rosTopic(prefix + "/block"), dds::StreamQos::sensor(true, 1),
                              [&](const Status&, const dds::fdds::SampleInfo&) {
                                answer("blocking");
                                std::unique_lock<std::mutex> lock(m);
                                never.wait(lock, [] { return false; });  // until the test's kill -9
                              });
    if (calib.waitForMatched(1, std::chrono::seconds(30))) std::cout << "peer " << gen << ": calib reader matched\n";
    std::cout.flush();
    const timespec guard{120, 0};
    sigtimedwait(&stop_signals, nullptr, &guard);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "shm_restart_peer: " << e.what() << "\n";
    return 1;
  }
}
