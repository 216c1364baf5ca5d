// lmsckf_launch when a component cannot be started (its binary missing, or
// being replaced at that moment): the graph stops the usual way - the others
// get SIGINT, the launcher names the component and exits 1 - instead of the
// launcher dying and leaving the others running.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "graph/graph_test_support.h"

namespace {

using namespace lmsckf::test::graph;
using namespace std::chrono_literals;

TEST(GraphLaunch, AComponentThatCannotBeStartedStopsTheGraph) {
  if (!fs::exists(kBin + "/lmsckf_launch")) GTEST_SKIP() << "lmsckf_launch not built";
  const fs::path dir = fs::temp_directory_path() / ("lmsckf_graph_launch_" + std::to_string(getpid()));
  fs::create_directories(dir);
  // A stand-in component that ignores the launcher's flags and runs until its SIGINT.
  const std::string waiter = (dir / "waiter.sh").string();
  std::ofstream(waiter) << "#!/bin/sh\nexec sleep 60\n";
  chmod(waiter.c_str(), 0755);
  const std::string graph = (dir / "graph.yaml").string();
  std::ofstream(graph) << "domain_id: 0\ntransport: shm\ncomponents:\n"
                       << "  - name: waiter\n    exe: " << waiter << "\n"
                       << "  - name: missing\n    exe: " << (dir / "no_such_component").string() << "\n";
  const std::string log = (dir / "launch.log").string();
  Child launch = spawn("lmsckf_launch", {graph, "--domain", "7"}, log);
  EXPECT_EQ(reap(launch, 30s), 1) << slurp(log);
  const std::string out = slurp(log);
  EXPECT_NE(out.find("[launch] cannot start " + (dir / "no_such_component").string() +
                     ": No such file or directory: stopping the graph"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("[launch] waiter stopped"), std::string::npos) << out;
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
