#pragma once
// Runs a shell command as a child process for tests that exercise a real
// binary (the CLI, python/h5py checkers): exit code and merged stdout+stderr.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace automoma::testing {

struct CommandResult {
  int exit_code = -1;  // -1 when it could not start or was killed by a signal
  std::string output;  // stdout + stderr
};

inline CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// `build/bin/automoma ARGS`.
inline CommandResult RunCli(const std::string& args) {
  return RunCommand(std::string(AUTOMOMA_BINARY_DIR) + "/bin/automoma " + args);
}

}  // namespace automoma::testing
