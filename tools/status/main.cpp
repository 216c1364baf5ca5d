// lmsckf_status: live table of the graph's health (lmsckf_msgs/ComponentStatus
// on /lmsckf/status), redrawn every second.
//   lmsckf_status [--domain N] [--transport ...] [--once | --final]
//   --once:  print after 3 s and exit
//   --final: print nothing until SIGINT/SIGTERM, then the table once (the last
//            status of every component, including the alive=false one each
//            sends when it stops, with its totals: tools/bench_graph.sh)
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "dds/cli_helpers.h"
#include "dds/component.h"
#include "dds/conversions.h"

namespace {
namespace ldds = lmsckf::dds;

struct Row {
  lmsckf_msgs::msg::ComponentStatus s;
  std::chrono::steady_clock::time_point rx;
};

int run(int argc, char** argv) {
  ldds::blockShutdownSignals();
  ldds::ComponentOptions opt = ldds::ComponentOptions::parse(argc, argv, "status");
  const bool once = ldds::takeFlag(opt.extra, "--once");
  const bool final_only = ldds::takeFlag(opt.extra, "--final");
  ldds::rejectUnknown(opt.extra);
  if (once && final_only) throw lmsckf::InputError("--final", "cannot be combined with --once");
  ldds::Participant participant(opt.dds);
  std::mutex m;
  std::map<std::string, Row> rows;
  ldds::Reader<lmsckf_msgs::msg::ComponentStatus> reader(
      participant, opt.topic(ldds::topic::kStatus), ldds::StreamQos::estimate(1),
      [&](const lmsckf_msgs::msg::ComponentStatus& s, const ldds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(m);
        rows[s.name()] = Row{s, std::chrono::steady_clock::now()};
      });
  std::atomic<bool> stop{false};
  std::condition_variable cv;
  std::thread sig([&] {
    ldds::waitForShutdown();
    stop = true;
    cv.notify_all();
  });
  auto print = [&] {
    std::lock_guard<std::mutex> lock(m);
    if (!once && !final_only) std::printf("\033[2J\033[H");
    std::printf("%-22s %-6s %-14s %9s %9s %10s %10s %7s  %s\n", "component", "alive", "state", "in [Hz]", "out [Hz]",
                "in total", "out total", "drops", "age / details");
    const auto now = std::chrono::steady_clock::now();
    for (const auto& [name, r] : rows) {
      std::string details;
      for (const auto& kv : r.s.details()) details += kv.key() + "=" + kv.value() + " ";
      const double age = std::chrono::duration<double>(now - r.rx).count();
      std::printf("%-22s %-6s %-14s %9.1f %9.1f %10llu %10llu %7llu  %.1fs %s\n", name.c_str(),
                  r.s.alive() ? (age < 3.0 ? "yes" : "stale") : "no", r.s.state().c_str(), r.s.rate_in_hz(),
                  r.s.rate_out_hz(), static_cast<unsigned long long>(r.s.messages_in()),
                  static_cast<unsigned long long>(r.s.messages_out()),
                  static_cast<unsigned long long>(r.s.queue_drops()), age, details.c_str());
    }
    std::fflush(stdout);
  };
  std::mutex wm;
  std::unique_lock<std::mutex> lock(wm);
  if (once) {
    cv.wait_for(lock, std::chrono::seconds(3), [&] { return stop.load(); });
    print();
  } else if (final_only) {
    cv.wait(lock, [&] { return stop.load(); });
    print();
  } else {
    while (!stop) {
      cv.wait_for(lock, std::chrono::seconds(1), [&] { return stop.load(); });
      print();
    }
  }
  if (!stop) ldds::requestShutdown();
  sig.join();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "lmsckf_status: " << e.what() << "\n";
    return 1;
  }
}
