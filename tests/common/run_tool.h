#pragma once
// Runs one of our executables from a test and captures what it prints.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "common/test_paths.h"

namespace lmsckf::test {

struct ToolRun {
  int rc = -1;      ///< exit code; -1 if the process did not exit normally
  std::string out;  ///< stdout and stderr together
};

/// Runs build/bin/<tool> <args> through the shell (args are shell words).
inline ToolRun runTool(const std::string& tool, const std::string& args) {
  ToolRun r;
  const std::string cmd = binDir() + "/" + tool + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), p)) r.out += buf.data();
  const int status = pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace lmsckf::test
