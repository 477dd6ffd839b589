// A client of a dqlite cluster over its wire protocol (cluster_wire.h): finds
// the leader (asking any node, following its answer), opens a database there
// and runs SQL with parameters; changes the membership. Every call is bounded
// by the timeout; errors name the node and what failed. docs/cluster.md.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cluster_wire.h"

namespace motion::cli::cluster {

// What went wrong in the last failed call, for callers that retry.
enum class Failure {
  kNone,
  kUnreachable,  // no node answered, or the connection broke mid-call
  kNoLeader,     // nodes answered but none knows a leader (no majority reachable)
  kNotLeader,    // the node is no longer the leader, or lost leadership mid-call (the outcome is unknown)
  kSql,          // the leader refused the statement (SQLite's error)
  kProtocol,     // an answer that does not parse
};

enum class Role : std::uint64_t { kVoter = 0, kStandby = 1, kSpare = 2 };

struct Member {
  std::uint64_t id = 0;
  std::string address;
  Role role = Role::kVoter;
};

struct ExecResult {
  std::uint64_t last_insert_id = 0;
  std::uint64_t rows_affected = 0;
};

struct ClientOptions {
  int timeout_ms = 10000;      // each request and answer
  int connect_ms = 2000;       // each TCP connect
  int leader_wait_ms = 10000;  // how long to wait for a leader to be elected
};

// "host:port" parsed; false when malformed (the port must be 1..65535).
bool split_address(const std::string& address, std::string* host, int* port);
// A --cluster value "a:1,b:2" as addresses; kInvalidArgument naming a bad one.
StatusOr<std::vector<std::string>> parse_cluster_list(const std::string& list);

class ClusterClient {
 public:
  // The leader of the cluster one of `addresses` belongs to.
  static StatusOr<std::unique_ptr<ClusterClient>> connect(const std::vector<std::string>& addresses,
                                                          const ClientOptions& options = {});
  // One node as it is (leader or not): for LEADER, DUMP and CLUSTER.
  static StatusOr<std::unique_ptr<ClusterClient>> connect_node(const std::string& address,
                                                               const ClientOptions& options = {});
  ~ClusterClient();
  ClusterClient(const ClusterClient&) = delete;
  ClusterClient& operator=(const ClusterClient&) = delete;

  // The leader this client talks to.
  const std::string& address() const { return address_; }
  std::uint64_t leader_id() const { return leader_id_; }
  Failure last_failure() const { return failure_; }
  std::uint64_t last_code() const { return code_; }
  // The last call was answered SQLITE_BUSY: nothing ran, the same call may be sent again.
  bool busy() const { return failure_ == Failure::kSql && (code_ & 0xff) == 5; }

  // Opens `database` (created when missing) for exec and query.
  Status open(const std::string& database);
  StatusOr<ExecResult> exec(const std::string& sql, const std::vector<Value>& params = {});
  StatusOr<Rows> query(const std::string& sql, const std::vector<Value>& params = {});

  Status add(std::uint64_t id, const std::string& address);
  Status assign(std::uint64_t id, Role role);
  Status remove(std::uint64_t id);
  StatusOr<std::vector<Member>> members();
  // The leader as this node knows it (address "" when it knows none).
  StatusOr<Member> leader();
  // The database's files as this node holds them (name, bytes): the database and its WAL.
  StatusOr<std::vector<std::pair<std::string, std::string>>> dump(const std::string& database);

 private:
  ClusterClient(int fd, std::string address, std::uint64_t id, ClientOptions options)
      : fd_(fd), address_(std::move(address)), leader_id_(id), options_(options) {}
  // Sends a request, reads its answer; a FAILURE answer becomes an error.
  StatusOr<std::string> call(Request type, const BodyWriter& body, Response expect);
  StatusOr<std::string> read_message(std::uint8_t* type);
  Status fail(Failure kind, const std::string& message);
  Status expect_empty(Request type, const BodyWriter& body, const std::string& what);

  int fd_;
  std::string address_;
  std::uint64_t leader_id_;
  ClientOptions options_;
  bool open_ = false;
  Failure failure_ = Failure::kNone;
  std::uint64_t code_ = 0;
};

// `call()` (a call on `c`) again, after pauses from 5 ms doubling to 200 ms, while the leader
// answers SQLITE_BUSY, for up to `wait_ms`. The leader runs one write transaction at a time
// and answers another connection's write with "database is locked" at once (as it does
// during a checkpoint), and takes one configuration change at a time.
template <typename F>
auto while_busy(const ClusterClient& c, F call, int wait_ms) -> decltype(call()) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(wait_ms);
  int pause_ms = 5;
  for (;;) {
    auto out = call();
    if (out.ok() || !c.busy() || std::chrono::steady_clock::now() > deadline) return out;
    std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms));
    pause_ms = std::min(pause_ms * 2, 200);
  }
}

}  // namespace motion::cli::cluster
