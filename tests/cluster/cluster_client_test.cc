// The dqlite wire-protocol client (tools/motion/cluster_client.h) against real
// `motion node` processes on 127.0.0.1, and against sockets that misbehave.
#include "cluster_client.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <thread>

#include "cluster_node.h"

namespace {

namespace fs = std::filesystem;
using motion::cli::cluster::ClientOptions;
using motion::cli::cluster::ClusterClient;
using motion::cli::cluster::Failure;
using motion::cli::cluster::Role;
using motion::cli::cluster::Value;
using motion_test::NodeProcess;

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("motion_cluster_client_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::unique_ptr<ClusterClient> leader_of(const std::vector<std::string>& addresses) {
  auto c = ClusterClient::connect(addresses);
  EXPECT_TRUE(c.ok()) << c.status().message();
  if (!c.ok()) return nullptr;
  EXPECT_TRUE((*c)->open("test").ok());
  return std::move(c).value();
}

// A listener that accepts and then, per `answer`, says nothing or writes bytes.
class FakeServer {
 public:
  explicit FakeServer(std::string answer) : answer_(std::move(answer)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::listen(fd_, 4);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    address_ = "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
    thread_ = std::thread([this] {
      const int c = ::accept(fd_, nullptr, nullptr);
      if (c < 0) return;
      char buf[64];
      (void)::recv(c, buf, sizeof buf, 0);  // the handshake and the request
      if (!answer_.empty()) (void)::send(c, answer_.data(), answer_.size(), MSG_NOSIGNAL);
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));
      ::close(c);
    });
  }
  ~FakeServer() {
    ::shutdown(fd_, SHUT_RDWR);
    ::close(fd_);
    thread_.join();
  }
  const std::string& address() const { return address_; }

 private:
  std::string answer_;
  int fd_ = -1;
  std::string address_;
  std::thread thread_;
};

TEST(ClusterClient, HandshakeAndLeaderOnOneNode) {
  NodeProcess n1(1, fresh_dir("one"));
  auto c = ClusterClient::connect({n1.address()});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ((*c)->address(), n1.address());
  EXPECT_EQ((*c)->leader_id(), 1u);
  auto members = (*c)->members();
  ASSERT_TRUE(members.ok()) << members.status().message();
  ASSERT_EQ(members->size(), 1u);
  EXPECT_EQ((*members)[0].address, n1.address());
  EXPECT_EQ((*members)[0].role, Role::kVoter);
}

TEST(ClusterClient, FollowsTheLeaderFromAFollower) {
  const fs::path dir = fresh_dir("redirect");
  NodeProcess n1(1, dir / "n1");
  NodeProcess n2(2, dir / "n2", n1.address());
  // Node 2 answers LEADER with node 1; the client ends up there.
  auto c = ClusterClient::connect({n2.address()});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ((*c)->address(), n1.address());
  auto members = (*c)->members();
  ASSERT_TRUE(members.ok());
  ASSERT_EQ(members->size(), 2u);
  EXPECT_EQ((*members)[1].id, 2u);
  EXPECT_EQ((*members)[1].role, Role::kVoter);  // ADD made it a spare, ASSIGN a voter
}

TEST(ClusterClient, ParametersOfEveryTypeRoundTrip) {
  NodeProcess n1(1, fresh_dir("params"));
  auto c = leader_of({n1.address()});
  ASSERT_TRUE(c);
  ASSERT_TRUE(c->exec("CREATE TABLE t(i, f, s, b, n)").ok());
  const std::string blob("\0\x01\xff zero bytes inside\0", 22);
  const std::vector<Value> row = {Value::of_integer(std::numeric_limits<std::int64_t>::min()), Value::of_float(-0.1),
                                  Value::of_text("h\xc3\xa9llo, seven"), Value::of_blob(blob), Value::null_value()};
  auto r = c->exec("INSERT INTO t VALUES(?1, ?2, ?3, ?4, ?5)", row);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->rows_affected, 1u);
  EXPECT_EQ(r->last_insert_id, 1u);
  auto q = c->query("SELECT i, f, s, b, n FROM t WHERE i = ?1", {row[0]});
  ASSERT_TRUE(q.ok()) << q.status().message();
  ASSERT_EQ(q->rows.size(), 1u);
  EXPECT_EQ(q->columns, (std::vector<std::string>{"i", "f", "s", "b", "n"}));
  EXPECT_EQ(q->rows[0], row);
  // Types the row carries, not the parameters': typeof() answers text.
  auto t = c->query("SELECT typeof(i), typeof(f), typeof(s), typeof(b), typeof(n) FROM t");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->rows[0][3].bytes, "blob");
  EXPECT_EQ(t->rows[0][4].bytes, "null");
}

TEST(ClusterClient, ManyRowsArriveInSeveralBatches) {
  NodeProcess n1(1, fresh_dir("rows"));
  auto c = leader_of({n1.address()});
  ASSERT_TRUE(c);
  ASSERT_TRUE(c->exec("CREATE TABLE t(k INTEGER PRIMARY KEY, v BLOB)").ok());
  // 400 rows of 1 KB: more than one answer buffer, so the rows come as parts.
  ASSERT_TRUE(c->exec("WITH RECURSIVE s(k) AS (SELECT 1 UNION ALL SELECT k + 1 FROM s WHERE k < 400) "
                      "INSERT INTO t SELECT k, zeroblob(1024) FROM s")
                  .ok());
  auto q = c->query("SELECT k, v FROM t ORDER BY k");
  ASSERT_TRUE(q.ok()) << q.status().message();
  ASSERT_EQ(q->rows.size(), 400u);
  for (std::size_t i = 0; i < q->rows.size(); ++i) {
    EXPECT_EQ(q->rows[i][0].integer, static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(q->rows[i][1].bytes.size(), 1024u);
  }
}

TEST(ClusterClient, DumpGivesTheNodesDatabaseAndWal) {
  const fs::path dir = fresh_dir("dump");
  NodeProcess n1(1, dir / "n1");
  NodeProcess n2(2, dir / "n2", n1.address());
  auto c = leader_of({n1.address()});
  ASSERT_TRUE(c);
  ASSERT_TRUE(c->exec("CREATE TABLE t(x)").ok());
  ASSERT_TRUE(c->exec("INSERT INTO t VALUES(?1)", {Value::of_text("dumped value")}).ok());
  // A follower's own copy: the pages it applied.
  auto follower = ClusterClient::connect_node(n2.address());
  ASSERT_TRUE(follower.ok());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::vector<std::pair<std::string, std::string>> files;
  do {
    auto d = (*follower)->dump("test");
    ASSERT_TRUE(d.ok()) << d.status().message();
    files = *d;
    if (files.size() == 2 && files[1].second.find("dumped value") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } while (std::chrono::steady_clock::now() < deadline);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].first, "test");
  EXPECT_EQ(files[1].first, "test-wal");
  EXPECT_EQ(files[0].second.compare(0, 16, std::string("SQLite format 3\0", 16)), 0);
  EXPECT_NE(files[1].second.find("dumped value"), std::string::npos);
}

TEST(ClusterClient, MembershipAddAssignRemove) {
  NodeProcess n1(1, fresh_dir("members"));
  auto c = leader_of({n1.address()});
  ASSERT_TRUE(c);
  // A member that never runs: added as a spare (no vote, no catching up), then removed.
  // (ASSIGN to voter is what `motion node --join` does: FollowsTheLeaderFromAFollower.)
  ASSERT_TRUE(c->add(77, "127.0.0.1:1").ok());
  const motion::Status assigned = c->assign(77, Role::kSpare);
  ASSERT_FALSE(assigned.ok());
  EXPECT_NE(assigned.message().find("assigning node 77 its role"), std::string::npos) << assigned.message();
  auto m = c->members();
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(m->size(), 2u);
  EXPECT_EQ((*m)[1].id, 77u);
  EXPECT_EQ((*m)[1].role, Role::kSpare);
  const motion::Status again = c->add(77, "127.0.0.1:2");
  EXPECT_FALSE(again.ok());
  ASSERT_TRUE(c->remove(77).ok());
  m = c->members();
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->size(), 1u);
}

TEST(ClusterClient, SqlErrorsAreNamed) {
  NodeProcess n1(1, fresh_dir("errors"));
  auto c = leader_of({n1.address()});
  ASSERT_TRUE(c);
  auto r = c->exec("CREATE TABLE (");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(c->last_failure(), Failure::kSql);
  EXPECT_NE(r.status().message().find("syntax error"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find(n1.address()), std::string::npos) << r.status().message();
  auto q = c->query("SELECT * FROM missing");
  ASSERT_FALSE(q.ok());
  EXPECT_NE(q.status().message().find("no such table: missing"), std::string::npos) << q.status().message();
  // The connection stays usable after an error.
  EXPECT_TRUE(c->query("SELECT 1").ok());
  std::vector<Value> too_many(256, Value::of_integer(1));
  EXPECT_FALSE(c->exec("SELECT 1", too_many).ok());
}

TEST(ClusterClient, AWriteWaitsForAnotherConnectionsTransaction) {
  NodeProcess n1(1, fresh_dir("busy"));
  auto a = leader_of({n1.address()});
  auto b = leader_of({n1.address()});
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(a->exec("CREATE TABLE t(x)").ok());
  ASSERT_TRUE(a->exec("BEGIN").ok());
  ASSERT_TRUE(a->exec("INSERT INTO t VALUES(1)").ok());
  // b's write meets a's open transaction: SQLITE_BUSY at once, nothing ran.
  auto refused = b->exec("INSERT INTO t VALUES(2)");
  ASSERT_FALSE(refused.ok());
  EXPECT_TRUE(b->busy()) << refused.status().message();
  std::thread commit([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_TRUE(a->exec("COMMIT").ok());
  });
  auto waited = motion::cli::cluster::while_busy(
      *b, [&] { return b->exec("INSERT INTO t VALUES(2)"); }, 10000);
  commit.join();
  ASSERT_TRUE(waited.ok()) << waited.status().message();
  auto q = a->query("SELECT x FROM t ORDER BY x");
  ASSERT_TRUE(q.ok());
  ASSERT_EQ(q->rows.size(), 2u);
  EXPECT_EQ(q->rows[1][0].integer, 2);
}

TEST(ClusterClient, NoNodeAnswers) {
  ClientOptions o;
  o.leader_wait_ms = 300;
  const std::string nobody = "127.0.0.1:" + std::to_string(motion_test::free_port());
  auto c = ClusterClient::connect({nobody}, o);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("no node of the cluster answers"), std::string::npos) << c.status().message();
  EXPECT_NE(c.status().message().find(nobody + ": cannot connect"), std::string::npos) << c.status().message();
  auto bad = ClusterClient::connect({"no-port"}, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("'no-port' is not HOST:PORT"), std::string::npos) << bad.status().message();
  EXPECT_FALSE(motion::cli::cluster::parse_cluster_list("127.0.0.1:9001,").ok());
  EXPECT_FALSE(motion::cli::cluster::parse_cluster_list("127.0.0.1:70000").ok());
}

TEST(ClusterClient, ASilentServerTimesOut) {
  FakeServer silent("");
  ClientOptions o;
  o.timeout_ms = 300;
  o.leader_wait_ms = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto c = ClusterClient::connect({silent.address()}, o);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("no answer within the timeout"), std::string::npos) << c.status().message();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

TEST(ClusterClient, AGarbledAnswerIsAProtocolError) {
  // A header announcing one word of type 200, then the word.
  std::string answer(
      "\x01\x00\x00\x00\xc8\x00\x00\x00"
      "12345678",
      16);
  FakeServer garbled(answer);
  ClientOptions o;
  o.leader_wait_ms = 0;
  auto c = ClusterClient::connect({garbled.address()}, o);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("answered type 200 where SERVER was expected"), std::string::npos)
      << c.status().message();
}

}  // namespace
