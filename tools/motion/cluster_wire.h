// dqlite's client wire protocol (version 1), the bytes only: messages are an
// 8-byte header (body length in 64-bit words, type, schema, 2 unused bytes)
// and a body of little-endian 64-bit words; text is zero-terminated and padded
// to a word, a blob is its length and its bytes padded to a word. Parameters
// are a tuple (a count and one type byte each, padded, then the values);
// a row is a word-padded header of 4-bit type codes, then the values.
// cluster_client.h speaks it over a socket.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "motion/status.h"

namespace motion::cli::cluster {

// Request and response types of the protocol.
enum class Request : std::uint8_t {
  kLeader = 0,
  kClient = 1,
  kOpen = 3,
  kExecSql = 8,
  kQuerySql = 9,
  kAdd = 12,
  kAssign = 13,
  kRemove = 14,
  kDump = 15,
  kCluster = 16,
};
enum class Response : std::uint8_t {
  kFailure = 0,
  kServer = 1,
  kWelcome = 2,
  kServers = 3,
  kDb = 4,
  kResult = 6,
  kRows = 7,
  kEmpty = 8,
  kFiles = 9,
};

inline constexpr std::uint64_t kProtocolVersion = 1;
inline constexpr std::size_t kHeaderBytes = 8;

// One SQL value, as a parameter or a column of a row.
struct Value {
  enum class Type : std::uint8_t { kInteger = 1, kFloat = 2, kText = 3, kBlob = 4, kNull = 5 };
  Type type = Type::kNull;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string bytes;  // text or blob

  static Value null_value() { return Value(); }
  static Value of_integer(std::int64_t v);
  static Value of_float(double v);
  static Value of_text(std::string v);
  static Value of_blob(std::string v);
  bool operator==(const Value& o) const;
};
using Row = std::vector<Value>;

struct Rows {
  std::vector<std::string> columns;
  std::vector<Row> rows;
};

// A message body being written.
class BodyWriter {
 public:
  void u64(std::uint64_t v);
  void u32_pair(std::uint32_t a, std::uint32_t b);
  void text(const std::string& s);
  // A parameter tuple (schema 0: at most 255 values).
  Status params(const std::vector<Value>& values);
  // Header and body of a request of `type`.
  std::string message(Request type) const;

 private:
  void pad();
  std::string body_;
};

// A response body being read; every read fails (false) past its end.
class BodyReader {
 public:
  explicit BodyReader(const std::string& body) : body_(body) {}
  bool u64(std::uint64_t* v);
  bool text(std::string* s);
  // The blob of a FILES entry or a value: its length word and padded bytes.
  bool blob(std::string* s);
  bool at_end() const { return pos_ == body_.size(); }
  // A ROWS body: the column names, then rows up to the end marker, appended to
  // `out`; *more is true when the batch ends with "more rows follow" (the next
  // ROWS answer, names repeated, continues it).
  bool rows(Rows* out, bool* more);

 private:
  bool row(std::size_t columns, Row* out);
  bool value(Value::Type type, Value* out);
  const std::string& body_;
  std::size_t pos_ = 0;
};

// Decodes a message header: the body's byte count and the response type.
void parse_header(const unsigned char header[kHeaderBytes], std::size_t* body_bytes, std::uint8_t* type);

// The name of a response type for errors ("ROWS", "type 42").
std::string response_name(std::uint8_t type);

}  // namespace motion::cli::cluster
