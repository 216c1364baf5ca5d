#pragma once
// Starts a process from a test with its stdout and stderr in a log file
// (posix_spawnp: argv[0] is searched in PATH when it has no '/').
#include <fcntl.h>
#include <spawn.h>
#include <sys/types.h>

#include <string>
#include <vector>

extern char** environ;

namespace lmsckf::test {

/// The child's pid, or -1 when it could not be started. `append` adds to an
/// existing log instead of replacing it.
inline pid_t spawnLogged(std::vector<std::string> argv_strings, const std::string& log, bool append) {
  std::vector<char*> argv;
  for (auto& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  if (posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

}  // namespace lmsckf::test
