// `smart-trocar serve` as a child process on a loopback port, for tests that kill and restart it.
#pragma once
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "tests/support.h"

extern char** environ;

namespace st::testing {

inline int FreeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

class ServeProcess {
 public:
  ServeProcess(std::filesystem::path db, int port, std::filesystem::path log)
      : db_(std::move(db)), port_(port), log_(std::move(log)) {}
  ~ServeProcess() {
    if (pid_ > 0) kill(SIGKILL);
  }

  // Spawns the server (stderr appended to the log) and waits until /healthz answers; false when it did
  // not come up within timeout_ms or exited first (its exit status is then in exit_status()).
  bool start(int timeout_ms = 10000) {
    const std::string exe = (binary_dir() / "smart-trocar").string();
    std::vector<std::string> args = {exe, "serve", "--db", db_.string(), "--listen",
                                     "127.0.0.1:" + std::to_string(port_)};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, log_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    const int rc = posix_spawn(&pid_, exe.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) return false;
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(0, 200000);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < deadline) {
      if (auto r = c.Get("/healthz"); r && r->status == 200) return true;
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = 0;
        exit_status_ = status;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  // Sends the signal and reaps the child; returns its wait status.
  int kill(int signal) {
    if (pid_ <= 0) return exit_status_;
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = 0;
    exit_status_ = status;
    return status;
  }
  int exit_status() const { return exit_status_; }
  int port() const { return port_; }

 private:
  std::filesystem::path db_;
  int port_;
  std::filesystem::path log_;
  pid_t pid_ = 0;
  int exit_status_ = -1;
};

}  // namespace st::testing
