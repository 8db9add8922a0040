#pragma once
// Runs the real automoma-server binary as a child process on ephemeral
// ports, for end-to-end tests over real sockets.

#include <string>
#include <vector>

#include "tests/common/temp_dir.h"

namespace automoma::testing {

class ServerProcess {
 public:
  /// Starts `binary` ("" = ServerBinary(), build/bin/automoma-server) with
  /// `extra_args` plus ephemeral --listen/--metrics and a --port-file; waits
  /// until both ports are known. On failure, started() is false and error()
  /// says why (with stderr).
  explicit ServerProcess(std::vector<std::string> extra_args = {}, std::string binary = "");
  ~ServerProcess();  // SIGKILL if still running

  bool started() const { return pid_ > 0 && grpc_port_ > 0; }
  const std::string& error() const { return error_; }
  std::string grpc_address() const { return "127.0.0.1:" + std::to_string(grpc_port_); }
  std::string metrics_address() const { return "127.0.0.1:" + std::to_string(metrics_port_); }

  /// Sends `signal` and waits up to timeout_s; returns the exit status
  /// (0..255), 128+signal if killed by a signal, or -1 on timeout.
  int StopWith(int signal, double timeout_s = 20.0);
  /// Everything the server wrote to stderr so far.
  std::string Stderr() const;

 private:
  int pid_ = -1;
  int grpc_port_ = 0;
  int metrics_port_ = 0;
  TempDir dir_{"automoma_server"};  // --port-file and stderr
  std::string error_;
};

/// Runs the server binary to completion with `args`; returns its exit code
/// and stderr (for start-up error tests).
struct RunResult {
  int exit_code = -1;
  std::string stderr_text;
};
RunResult RunServerToExit(const std::vector<std::string>& args, double timeout_s = 20.0);

std::string ServerBinary();

}  // namespace automoma::testing
