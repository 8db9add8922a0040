#include "tests/service/server_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace automoma::testing {
namespace {

int Spawn(const std::vector<std::string>& args, const std::string& stderr_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Waits for `pid`; returns exit code, 128+signal, or -1 on timeout.
int WaitFor(int pid, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    const int r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

}  // namespace

std::string ServerBinary() { return std::string(AUTOMOMA_BINARY_DIR) + "/bin/automoma-server"; }

ServerProcess::ServerProcess(std::vector<std::string> extra_args, std::string binary) {
  if (binary.empty()) binary = ServerBinary();
  const std::string port_file = dir_.string() + "/ports";
  std::vector<std::string> args = {binary,        "--listen",    "127.0.0.1:0", "--metrics",
                                   "127.0.0.1:0", "--port-file", port_file};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  pid_ = Spawn(args, dir_.string() + "/stderr");
  if (pid_ <= 0) {
    error_ = "cannot spawn " + binary;
    return;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(port_file);
    if (in >> grpc_port_ >> metrics_port_) return;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      error_ = "server exited during start-up: " + Stderr();
      pid_ = -1;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  error_ = "server did not report its ports within 30 s: " + Stderr();
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    WaitFor(pid_, 10);
  }
  // dir_ removes itself after this.
}

int ServerProcess::StopWith(int signal, double timeout_s) {
  if (pid_ <= 0) return -1;
  kill(pid_, signal);
  const int code = WaitFor(pid_, timeout_s);
  if (code >= 0) pid_ = -1;
  return code;
}

std::string ServerProcess::Stderr() const { return ReadFile(dir_.string() + "/stderr"); }

RunResult RunServerToExit(const std::vector<std::string>& args, double timeout_s) {
  const TempDir dir("automoma_server");
  std::vector<std::string> full = {ServerBinary()};
  full.insert(full.end(), args.begin(), args.end());
  RunResult result;
  const int pid = Spawn(full, dir.string() + "/stderr");
  if (pid > 0) {
    result.exit_code = WaitFor(pid, timeout_s);
    if (result.exit_code < 0) {
      kill(pid, SIGKILL);
      WaitFor(pid, 5);
    }
  }
  result.stderr_text = ReadFile(dir.string() + "/stderr");
  return result;
}

}  // namespace automoma::testing
