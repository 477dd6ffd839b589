#include "cluster_client.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

namespace motion::cli::cluster {
namespace {

using Clock = std::chrono::steady_clock;

// SQLite's extended codes dqlite answers with when the node is not (or no longer) the leader.
constexpr std::uint64_t kNotLeaderCode = 10 | (40 << 8);
constexpr std::uint64_t kLeadershipLostCode = 10 | (41 << 8);
// The biggest answer read (a dump of a big library; dqlite keeps it in memory anyway).
constexpr std::size_t kMaxAnswerBytes = std::size_t{4} << 30;

int remaining_ms(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left > 0 ? static_cast<int>(left) : 0;
}

// Waits until `fd` is readable or writable; false on timeout.
bool wait_fd(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int rc = ::poll(&p, 1, remaining_ms(deadline));
    if (rc > 0) return true;
    if (rc == 0) return false;
    if (errno != EINTR) return false;
  }
}

// A non-blocking TCP connection to `address`, or an error naming it.
StatusOr<int> dial(const std::string& address, int timeout_ms) {
  std::string host;
  int port = 0;
  if (!split_address(address, &host, &port)) {
    return Status(ErrorCode::kInvalidArgument, "'" + address + "' is not HOST:PORT");
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0) {
    return Status(ErrorCode::kIo, address + ": cannot resolve '" + host + "': " + gai_strerror(rc));
  }
  std::string why = "no address";
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  for (addrinfo* a = found; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) continue;
    int rc = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      if (!wait_fd(fd, POLLOUT, deadline)) {
        why = "no answer within " + std::to_string(timeout_ms) + " ms";
        ::close(fd);
        continue;
      }
      int err = 0;
      socklen_t len = sizeof err;
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      rc = err == 0 ? 0 : -1;
      errno = err;
    }
    if (rc != 0) {
      why = std::strerror(errno);
      ::close(fd);
      continue;
    }
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::freeaddrinfo(found);
    return fd;
  }
  ::freeaddrinfo(found);
  return Status(ErrorCode::kIo, address + ": cannot connect: " + why);
}

bool send_all(int fd, const std::string& data, Clock::time_point deadline) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::send(fd, data.data() + done, data.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      if (!wait_fd(fd, POLLOUT, deadline)) return false;
    } else {
      return false;
    }
  }
  return true;
}

// Reads exactly `n` bytes; "" on success, else why not.
std::string recv_all(int fd, char* out, std::size_t n, Clock::time_point deadline) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t got = ::recv(fd, out + done, n - done, 0);
    if (got > 0) {
      done += static_cast<std::size_t>(got);
    } else if (got == 0) {
      return "the node closed the connection";
    } else if (errno == EAGAIN || errno == EINTR) {
      if (!wait_fd(fd, POLLIN, deadline)) return "no answer within the timeout";
    } else {
      return std::strerror(errno);
    }
  }
  return "";
}

}  // namespace

bool split_address(const std::string& address, std::string* host, int* port) {
  const std::size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) return false;
  const std::string digits = address.substr(colon + 1);
  if (digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos) return false;
  *port = std::stoi(digits);
  *host = address.substr(0, colon);
  if (host->size() > 2 && host->front() == '[' && host->back() == ']') *host = host->substr(1, host->size() - 2);
  return *port >= 1 && *port <= 65535;
}

StatusOr<std::vector<std::string>> parse_cluster_list(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string a = list.substr(start, comma - start);
    std::string host;
    int port = 0;
    if (!split_address(a, &host, &port)) {
      return Status(ErrorCode::kInvalidArgument,
                    "--cluster takes HOST:PORT[,HOST:PORT...] (port 1..65535); '" + a + "' is not one");
    }
    out.push_back(a);
    start = comma + 1;
  }
  return out;
}

ClusterClient::~ClusterClient() {
  if (fd_ >= 0) ::close(fd_);
}

Status ClusterClient::fail(Failure kind, const std::string& message) {
  failure_ = kind;
  return Status(kind == Failure::kSql ? ErrorCode::kInvalidArgument : ErrorCode::kIo, message);
}

StatusOr<std::string> ClusterClient::read_message(std::uint8_t* type) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(options_.timeout_ms);
  unsigned char header[kHeaderBytes];
  std::string why = recv_all(fd_, reinterpret_cast<char*>(header), sizeof header, deadline);
  if (!why.empty()) return fail(Failure::kUnreachable, address_ + ": " + why);
  std::size_t bytes = 0;
  parse_header(header, &bytes, type);
  if (bytes > kMaxAnswerBytes)
    return fail(Failure::kProtocol, address_ + ": an answer of " + std::to_string(bytes) + " bytes");
  std::string body(bytes, '\0');
  why = recv_all(fd_, body.data(), bytes, deadline);
  if (!why.empty()) return fail(Failure::kUnreachable, address_ + ": " + why);
  return body;
}

StatusOr<std::string> ClusterClient::call(Request type, const BodyWriter& body, Response expect) {
  failure_ = Failure::kNone;
  code_ = 0;
  if (fd_ < 0) return fail(Failure::kUnreachable, address_ + ": the connection is closed");
  const auto deadline = Clock::now() + std::chrono::milliseconds(options_.timeout_ms);
  if (!send_all(fd_, body.message(type), deadline)) {
    return fail(Failure::kUnreachable, address_ + ": cannot send the request: " + std::strerror(errno));
  }
  std::uint8_t got = 0;
  StatusOr<std::string> answer = read_message(&got);
  if (!answer.ok()) {
    ::close(fd_);
    fd_ = -1;
    return answer.status();
  }
  if (got == static_cast<std::uint8_t>(Response::kFailure)) {
    BodyReader r(*answer);
    std::string message;
    if (!r.u64(&code_) || !r.text(&message)) return fail(Failure::kProtocol, address_ + ": a malformed FAILURE answer");
    const bool not_leader = code_ == kNotLeaderCode || code_ == kLeadershipLostCode;
    if (code_ == kLeadershipLostCode) message = "leadership lost while the statement ran (it may or may not be stored)";
    return fail(not_leader ? Failure::kNotLeader : Failure::kSql, address_ + ": " + message);
  }
  if (got != static_cast<std::uint8_t>(expect)) {
    return fail(Failure::kProtocol, address_ + ": answered " + response_name(got) + " where " +
                                        response_name(static_cast<std::uint8_t>(expect)) + " was expected");
  }
  return answer;
}

StatusOr<std::unique_ptr<ClusterClient>> ClusterClient::connect_node(const std::string& address,
                                                                     const ClientOptions& options) {
  MOTION_ASSIGN_OR_RETURN(const int fd, dial(address, options.connect_ms));
  std::unique_ptr<ClusterClient> c(new ClusterClient(fd, address, 0, options));
  std::string version;
  for (int i = 0; i < 8; ++i) version.push_back(static_cast<char>((kProtocolVersion >> (8 * i)) & 0xff));
  if (!send_all(fd, version, Clock::now() + std::chrono::milliseconds(options.timeout_ms))) {
    return Status(ErrorCode::kIo, address + ": cannot send the handshake");
  }
  return c;
}

StatusOr<Member> ClusterClient::leader() {
  BodyWriter b;
  b.u64(0);
  MOTION_ASSIGN_OR_RETURN(const std::string answer, call(Request::kLeader, b, Response::kServer));
  BodyReader r(answer);
  Member m;
  if (!r.u64(&m.id) || !r.text(&m.address)) return fail(Failure::kProtocol, address_ + ": a malformed SERVER answer");
  return m;
}

StatusOr<std::unique_ptr<ClusterClient>> ClusterClient::connect(const std::vector<std::string>& addresses,
                                                                const ClientOptions& options) {
  if (addresses.empty()) return Status(ErrorCode::kInvalidArgument, "no cluster address given");
  const auto deadline = Clock::now() + std::chrono::milliseconds(options.leader_wait_ms);
  std::string why;
  bool answered = false;
  for (;;) {
    for (const std::string& a : addresses) {
      StatusOr<std::unique_ptr<ClusterClient>> c = connect_node(a, options);
      if (!c.ok()) {
        why += "\n  " + c.status().message();
        continue;
      }
      StatusOr<Member> leader = (*c)->leader();
      if (!leader.ok()) {
        why += "\n  " + leader.status().message();
        continue;
      }
      answered = true;
      if (leader->address.empty()) {
        why += "\n  " + a + ": knows no leader";
        continue;
      }
      if (leader->address == a) {
        (*c)->leader_id_ = leader->id;
        return c;
      }
      // Redirected: the leader itself must confirm.
      StatusOr<std::unique_ptr<ClusterClient>> there = connect_node(leader->address, options);
      if (there.ok()) {
        StatusOr<Member> again = (*there)->leader();
        if (again.ok() && again->address == leader->address) {
          (*there)->leader_id_ = again->id;
          return there;
        }
      }
      why += "\n  " + a + " names the leader " + leader->address + ", which does not confirm";
    }
    if (Clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    why.clear();
    answered = false;
  }
  const std::string what =
      answered ? "the cluster has no leader (is a majority of its voters running?)" : "no node of the cluster answers";
  return Status(ErrorCode::kIo, what + why);
}

Status ClusterClient::open(const std::string& database) {
  BodyWriter b;
  b.text(database);
  b.u64(0);
  b.text("volatile");
  StatusOr<std::string> answer = call(Request::kOpen, b, Response::kDb);
  if (!answer.ok()) return answer.status();
  open_ = true;
  return Status();
}

StatusOr<ExecResult> ClusterClient::exec(const std::string& sql, const std::vector<Value>& params) {
  if (!open_) return fail(Failure::kSql, address_ + ": no database is open");
  BodyWriter b;
  b.u64(0);
  b.text(sql);
  if (Status s = b.params(params); !s.ok()) return s;
  StatusOr<std::string> answer = call(Request::kExecSql, b, Response::kResult);
  if (!answer.ok()) return answer.status();
  BodyReader r(*answer);
  ExecResult out;
  if (!r.u64(&out.last_insert_id) || !r.u64(&out.rows_affected)) {
    return fail(Failure::kProtocol, address_ + ": a malformed RESULT answer");
  }
  return out;
}

StatusOr<Rows> ClusterClient::query(const std::string& sql, const std::vector<Value>& params) {
  if (!open_) return fail(Failure::kSql, address_ + ": no database is open");
  BodyWriter b;
  b.u64(0);
  b.text(sql);
  if (Status s = b.params(params); !s.ok()) return s;
  StatusOr<std::string> answer = call(Request::kQuerySql, b, Response::kRows);
  if (!answer.ok()) return answer.status();
  Rows out;
  bool more = false;
  {
    BodyReader r(*answer);
    if (!r.rows(&out, &more)) return fail(Failure::kProtocol, address_ + ": a malformed ROWS answer");
  }
  while (more) {
    std::uint8_t type = 0;
    StatusOr<std::string> next = read_message(&type);
    if (!next.ok()) {
      ::close(fd_);  // mid-answer: what follows on the connection is not a message start
      fd_ = -1;
      return next.status();
    }
    if (type != static_cast<std::uint8_t>(Response::kRows)) {
      return fail(Failure::kProtocol, address_ + ": answered " + response_name(type) + " amid the rows");
    }
    BodyReader r(*next);
    if (!r.rows(&out, &more)) {
      return fail(Failure::kProtocol, address_ + ": a malformed ROWS answer");
    }
  }
  return out;
}

Status ClusterClient::expect_empty(Request type, const BodyWriter& body, const std::string& what) {
  StatusOr<std::string> answer = call(type, body, Response::kEmpty);
  if (!answer.ok()) return Status(answer.status().code(), what + ": " + answer.status().message());
  return Status();
}

Status ClusterClient::add(std::uint64_t id, const std::string& address) {
  BodyWriter b;
  b.u64(id);
  b.text(address);
  return expect_empty(Request::kAdd, b, "adding node " + std::to_string(id) + " at " + address);
}

Status ClusterClient::assign(std::uint64_t id, Role role) {
  BodyWriter b;
  b.u64(id);
  b.u64(static_cast<std::uint64_t>(role));
  return expect_empty(Request::kAssign, b, "assigning node " + std::to_string(id) + " its role");
}

Status ClusterClient::remove(std::uint64_t id) {
  BodyWriter b;
  b.u64(id);
  return expect_empty(Request::kRemove, b, "removing node " + std::to_string(id));
}

StatusOr<std::vector<Member>> ClusterClient::members() {
  BodyWriter b;
  b.u64(1);  // format 1: id, address and role
  StatusOr<std::string> answer = call(Request::kCluster, b, Response::kServers);
  if (!answer.ok()) return answer.status();
  BodyReader r(*answer);
  std::uint64_t n = 0;
  if (!r.u64(&n)) return fail(Failure::kProtocol, address_ + ": a malformed SERVERS answer");
  std::vector<Member> out;
  for (std::uint64_t i = 0; i < n; ++i) {
    Member m;
    std::uint64_t role = 0;
    if (!r.u64(&m.id) || !r.text(&m.address) || !r.u64(&role)) {
      return fail(Failure::kProtocol, address_ + ": a malformed SERVERS answer");
    }
    m.role = static_cast<Role>(role);
    out.push_back(std::move(m));
  }
  return out;
}

StatusOr<std::vector<std::pair<std::string, std::string>>> ClusterClient::dump(const std::string& database) {
  BodyWriter b;
  b.text(database);
  StatusOr<std::string> answer = call(Request::kDump, b, Response::kFiles);
  if (!answer.ok()) return answer.status();
  BodyReader r(*answer);
  std::uint64_t n = 0;
  if (!r.u64(&n)) return fail(Failure::kProtocol, address_ + ": a malformed FILES answer");
  std::vector<std::pair<std::string, std::string>> out;
  for (std::uint64_t i = 0; i < n; ++i) {
    std::string name, bytes;
    if (!r.text(&name) || !r.blob(&bytes)) return fail(Failure::kProtocol, address_ + ": a malformed FILES answer");
    out.emplace_back(std::move(name), std::move(bytes));
  }
  return out;
}

}  // namespace motion::cli::cluster
