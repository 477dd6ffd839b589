// motion node --id N --address HOST:PORT --data DIR [--join HOST:PORT,...]: one dqlite
// node with the extension on every connection it opens (docs/cluster.md).
#include <dlfcn.h>
extern "C" {  // dqlite.h (1.11) declares its C functions without extern "C"
#include <dqlite.h>
}
#include <signal.h>
#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cluster_client.h"
#include "library_db.h"

namespace motion::cli {
namespace {

namespace fs = std::filesystem;
using cluster::ClusterClient;

// The one-way network latency dqlite tunes Raft's timeouts to: heartbeats every 1.5 x,
// an election after 15 x (0.75 s) without one. Loopback and a LAN are well below it; the
// election timeout bounds how long writes stop when the leader dies (docs/cluster.md).
constexpr unsigned kLatencyMs = 50;

// The extension's entry point registered for every connection this process opens,
// dqlite's own included (the leader runs the SQL; followers only apply pages).
Status register_extension() {
  const std::string path = extension_path();
  void* lib = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) return Status(ErrorCode::kIo, "cannot load the SQLite extension " + path + ": " + ::dlerror());
  void* init = ::dlsym(lib, "sqlite3_motion_init");
  if (!init) return Status(ErrorCode::kIo, path + ": no sqlite3_motion_init (set MOTION_EXTENSION to the extension)");
  // The POSIX dlsym convention: an object pointer that holds a function's address.
  void (*entry)(void) = nullptr;
  static_assert(sizeof entry == sizeof init);
  std::memcpy(&entry, &init, sizeof entry);
  if (sqlite3_auto_extension(entry) != SQLITE_OK) return Status(ErrorCode::kIo, "sqlite3_auto_extension failed");
  return Status();
}

// dqlite keeps its Raft state in these; a directory without them holds a new node.
bool has_raft_state(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "metadata1", ec) || fs::exists(dir / "metadata2", ec);
}

// Raft takes one configuration change at a time (two nodes joining at once): asked again.
constexpr int kBusyRetryMs = 30000;

// Asks the leader of `join` to add this node (id, address) as a voter, unless it is in already.
Status join_cluster(const std::vector<std::string>& join, std::uint64_t id, const std::string& address,
                    bool restarting) {
  MOTION_ASSIGN_OR_RETURN(std::unique_ptr<ClusterClient> c, ClusterClient::connect(join));
  MOTION_ASSIGN_OR_RETURN(std::vector<cluster::Member> members, c->members());
  for (const cluster::Member& m : members) {
    if (m.id == id && m.address == address) {
      if (restarting) return Status();
      return Status(ErrorCode::kInvalidArgument, "node " + std::to_string(id) + " at " + address +
                                                     " is in the cluster already but this data directory is new; "
                                                     "remove it from the cluster first or reuse its data directory");
    }
    if (m.id == id) {
      return Status(ErrorCode::kInvalidArgument, "id clash: node " + std::to_string(id) + " is in the cluster at " +
                                                     m.address + "; give this node another --id");
    }
    if (m.address == address) {
      return Status(ErrorCode::kInvalidArgument,
                    "address clash: " + address + " belongs to node " + std::to_string(m.id) + " of the cluster");
    }
  }
  MOTION_RETURN_IF_ERROR(cluster::while_busy(
      *c, [&] { return c->add(id, address); }, kBusyRetryMs));
  return cluster::while_busy(
      *c, [&] { return c->assign(id, cluster::Role::kVoter); }, kBusyRetryMs);
}

struct NodeOptions {
  std::uint64_t id = 0;
  std::string address;
  fs::path data;
  std::vector<std::string> join;
};

Status parse_node_options(const Args& args, NodeOptions* o) {
  for (const char* required : {"--id", "--address", "--data"}) {
    if (!args.has(required)) return Status(ErrorCode::kInvalidArgument, std::string(required) + " is required");
  }
  const std::string id = args.get("--id");
  if (id.empty() || id.size() > 18 || id.find_first_not_of("0123456789") != std::string::npos || std::stoull(id) == 0) {
    return Status(ErrorCode::kInvalidArgument, "--id takes a whole number 1..10^18, not '" + id + "'");
  }
  o->id = std::stoull(id);
  o->address = args.get("--address");
  std::string host;
  int port = 0;
  if (!cluster::split_address(o->address, &host, &port)) {
    return Status(ErrorCode::kInvalidArgument, "--address takes HOST:PORT (port 1..65535), not '" + o->address + "'");
  }
  o->data = args.get("--data");
  if (args.has("--join")) {
    MOTION_ASSIGN_OR_RETURN(o->join, cluster::parse_cluster_list(args.get("--join")));
  }
  return Status();
}

}  // namespace

int run_node(const Args& args) {
  NodeOptions o;
  if (Status s = parse_node_options(args, &o); !s.ok()) return usage_fail("node", s.message());
  std::error_code ec;
  fs::create_directories(o.data, ec);
  if (ec) return fail(Status(ErrorCode::kIo, o.data.string() + ": cannot create the data directory: " + ec.message()));
  const bool restarting = has_raft_state(o.data);
  if (!restarting && o.join.empty() && o.id != 1) {
    return usage_fail("node",
                      "a new cluster starts with --id 1 (dqlite bootstraps node 1 only); "
                      "give --join HOST:PORT to add node " +
                          std::to_string(o.id) + " to a running cluster");
  }
  if (!restarting && !o.join.empty() && o.id == 1) {
    return usage_fail("node", "--id 1 founds a new cluster; a node that joins one takes another id");
  }
  MOTION_RETURN_IF_ERROR_CLI(register_extension());

  // SIGINT and SIGTERM are taken by sigwait below; blocked before dqlite starts its threads.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  dqlite_node* node = nullptr;
  const std::string where = "node " + std::to_string(o.id) + " at " + o.address;
  if (dqlite_node_create(o.id, o.address.c_str(), o.data.c_str(), &node) != 0) {
    const std::string why = node ? dqlite_node_errmsg(node) : "out of memory";
    if (node) dqlite_node_destroy(node);
    return fail(Status(ErrorCode::kIo, where + ": cannot create the node: " + why));
  }
  if (dqlite_node_set_bind_address(node, o.address.c_str()) != 0) {
    dqlite_node_destroy(node);
    return fail(Status(ErrorCode::kIo, "cannot listen on " + o.address +
                                           " (a numeric IPv4 address and a free port, e.g. 127.0.0.1:9001)"));
  }
  dqlite_node_set_network_latency_ms(node, kLatencyMs);
  if (dqlite_node_start(node) != 0) {
    const std::string why = dqlite_node_errmsg(node);
    dqlite_node_destroy(node);
    return fail(Status(ErrorCode::kIo, where + ": cannot start: " + why));
  }
  int rc = 0;
  if (!o.join.empty()) {
    if (Status s = join_cluster(o.join, o.id, o.address, restarting); !s.ok()) {
      std::cerr << "motion: " << where << ": cannot join the cluster at " << args.get("--join") << ": " << s.message()
                << "\n";
      rc = kExitFailure;
    }
  }
  if (rc == 0) {
    std::cout << "motion node: " << where << " running (data " << o.data.string() << ")" << std::endl;
    int sig = 0;
    sigwait(&stop_signals, &sig);
    note(where + ": stopping on " + (sig == SIGINT ? "SIGINT" : "SIGTERM"));
  }
  dqlite_node_stop(node);
  dqlite_node_destroy(node);
  if (rc == 0) std::cout << "motion node: " << where << " stopped" << std::endl;
  return rc;
}

}  // namespace motion::cli
