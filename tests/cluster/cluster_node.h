// `motion node` processes for the cluster client's tests: on 127.0.0.1, free ports,
// killed with the test (PR_SET_PDEATHSIG) and at the end of their scope.
#pragma once

#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "cluster_client.h"

namespace motion_test {

// A TCP port nothing listens on right now.
inline int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

class NodeProcess {
 public:
  // Starts node `id` (joining `join` unless empty); waits until it answers LEADER.
  NodeProcess(int id, const std::filesystem::path& data, const std::string& join = "")
      : address_("127.0.0.1:" + std::to_string(free_port())) {
    std::vector<std::string> argv = {MOTION_CLI_PATH, "node",   "--id",   std::to_string(id),
                                     "--address",     address_, "--data", data.string()};
    if (!join.empty()) {
      argv.push_back("--join");
      argv.push_back(join);
    }
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      std::vector<char*> args;
      for (std::string& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      auto c = motion::cli::cluster::ClusterClient::connect_node(address_);
      if (c.ok() && (*c)->leader().ok()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  ~NodeProcess() {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  NodeProcess(const NodeProcess&) = delete;
  NodeProcess& operator=(const NodeProcess&) = delete;
  const std::string& address() const { return address_; }

 private:
  std::string address_;
  pid_t pid_ = -1;
};

}  // namespace motion_test
