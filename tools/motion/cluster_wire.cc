#include "cluster_wire.h"

#include <cstring>

namespace motion::cli::cluster {
namespace {

constexpr std::uint64_t kRowsDone = 0xffffffffffffffffULL;
constexpr std::uint64_t kRowsPart = 0xeeeeeeeeeeeeeeeeULL;
// Row types beyond the five SQLite ones: dqlite's UNIXTIME, ISO8601 and BOOLEAN.
constexpr std::uint8_t kUnixTime = 9;
constexpr std::uint8_t kIso8601 = 10;
constexpr std::uint8_t kBoolean = 11;

std::size_t padded(std::size_t n) { return (n + 7) / 8 * 8; }

std::uint64_t load_u64(const char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

void store_u64(std::string* out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

}  // namespace

Value Value::of_integer(std::int64_t v) {
  Value x;
  x.type = Type::kInteger;
  x.integer = v;
  return x;
}
Value Value::of_float(double v) {
  Value x;
  x.type = Type::kFloat;
  x.real = v;
  return x;
}
Value Value::of_text(std::string v) {
  Value x;
  x.type = Type::kText;
  x.bytes = std::move(v);
  return x;
}
Value Value::of_blob(std::string v) {
  Value x;
  x.type = Type::kBlob;
  x.bytes = std::move(v);
  return x;
}
bool Value::operator==(const Value& o) const {
  if (type != o.type) return false;
  switch (type) {
    case Type::kInteger: return integer == o.integer;
    case Type::kFloat: return std::memcmp(&real, &o.real, sizeof real) == 0;
    case Type::kText:
    case Type::kBlob: return bytes == o.bytes;
    case Type::kNull: return true;
  }
  return false;
}

void BodyWriter::pad() { body_.resize(padded(body_.size()), '\0'); }

void BodyWriter::u64(std::uint64_t v) { store_u64(&body_, v); }

void BodyWriter::u32_pair(std::uint32_t a, std::uint32_t b) { u64(std::uint64_t{a} | (std::uint64_t{b} << 32)); }

void BodyWriter::text(const std::string& s) {
  body_ += s;
  body_.push_back('\0');
  pad();
}

Status BodyWriter::params(const std::vector<Value>& values) {
  if (values.size() > 255) {
    return Status(ErrorCode::kLimit, "at most 255 SQL parameters per statement, not " + std::to_string(values.size()));
  }
  body_.push_back(static_cast<char>(values.size()));
  for (const Value& v : values) body_.push_back(static_cast<char>(v.type));
  pad();
  for (const Value& v : values) {
    switch (v.type) {
      case Value::Type::kInteger: u64(static_cast<std::uint64_t>(v.integer)); break;
      case Value::Type::kFloat: {
        std::uint64_t bits = 0;
        std::memcpy(&bits, &v.real, sizeof bits);
        u64(bits);
        break;
      }
      case Value::Type::kText:
        if (v.bytes.find('\0') != std::string::npos) {
          return Status(ErrorCode::kInvalidArgument, "a text parameter holds a zero byte (pass it as a blob)");
        }
        text(v.bytes);
        break;
      case Value::Type::kBlob:
        u64(v.bytes.size());
        body_ += v.bytes;
        pad();
        break;
      case Value::Type::kNull: u64(0); break;
    }
  }
  return Status();
}

std::string BodyWriter::message(Request type) const {
  std::string out;
  const std::uint64_t words = body_.size() / 8;
  // words (32 bits), type, schema 0, two unused bytes.
  store_u64(&out, (words & 0xffffffffULL) | (std::uint64_t{static_cast<std::uint8_t>(type)} << 32));
  return out + body_;
}

bool BodyReader::u64(std::uint64_t* v) {
  if (body_.size() - pos_ < 8) return false;
  *v = load_u64(body_.data() + pos_);
  pos_ += 8;
  return true;
}

bool BodyReader::text(std::string* s) {
  const std::size_t end = body_.find('\0', pos_);
  if (end == std::string::npos) return false;
  const std::size_t next = padded(end + 1);
  if (next > body_.size()) return false;
  s->assign(body_, pos_, end - pos_);
  pos_ = next;
  return true;
}

bool BodyReader::blob(std::string* s) {
  std::uint64_t n = 0;
  if (!u64(&n) || n > body_.size() - pos_ || padded(n) > body_.size() - pos_) return false;
  s->assign(body_, pos_, n);
  pos_ += padded(n);
  return true;
}

bool BodyReader::value(Value::Type type, Value* out) {
  out->type = type;
  std::uint64_t w = 0;
  switch (static_cast<std::uint8_t>(type)) {
    case static_cast<std::uint8_t>(Value::Type::kInteger):
    case kUnixTime:
    case kBoolean:
      out->type = Value::Type::kInteger;
      if (!u64(&w)) return false;
      out->integer = static_cast<std::int64_t>(w);
      return true;
    case static_cast<std::uint8_t>(Value::Type::kFloat):
      if (!u64(&w)) return false;
      std::memcpy(&out->real, &w, sizeof w);
      return true;
    case static_cast<std::uint8_t>(Value::Type::kText):
    case kIso8601: out->type = Value::Type::kText; return text(&out->bytes);
    case static_cast<std::uint8_t>(Value::Type::kBlob): return blob(&out->bytes);
    case static_cast<std::uint8_t>(Value::Type::kNull): return u64(&w);
    default: return false;
  }
}

bool BodyReader::row(std::size_t columns, Row* out) {
  const std::size_t header = padded((columns + 1) / 2);
  if (body_.size() - pos_ < header) return false;
  const std::size_t start = pos_;
  pos_ += header;
  out->resize(columns);
  for (std::size_t c = 0; c < columns; ++c) {
    const auto byte = static_cast<unsigned char>(body_[start + c / 2]);
    const auto type = static_cast<std::uint8_t>(c % 2 == 0 ? byte & 0x0f : byte >> 4);
    if (!value(static_cast<Value::Type>(type), &(*out)[c])) return false;
  }
  return true;
}

bool BodyReader::rows(Rows* out, bool* more) {
  std::uint64_t n = 0;
  if (!u64(&n) || n > body_.size() / 8) return false;
  const auto columns = static_cast<std::size_t>(n);
  out->columns.resize(columns);
  for (std::string& name : out->columns) {
    if (!text(&name)) return false;
  }
  for (;;) {
    if (body_.size() - pos_ < 8) return false;
    const std::uint64_t marker = load_u64(body_.data() + pos_);
    if (marker == kRowsDone || marker == kRowsPart) {
      pos_ += 8;
      *more = marker == kRowsPart;
      return true;
    }
    Row r;
    if (columns == 0 || !row(columns, &r)) return false;
    out->rows.push_back(std::move(r));
  }
}

void parse_header(const unsigned char header[kHeaderBytes], std::size_t* body_bytes, std::uint8_t* type) {
  const std::uint64_t w = load_u64(reinterpret_cast<const char*>(header));
  *body_bytes = static_cast<std::size_t>(w & 0xffffffffULL) * 8;
  *type = static_cast<std::uint8_t>((w >> 32) & 0xff);
}

std::string response_name(std::uint8_t type) {
  switch (static_cast<Response>(type)) {
    case Response::kFailure: return "FAILURE";
    case Response::kServer: return "SERVER";
    case Response::kWelcome: return "WELCOME";
    case Response::kServers: return "SERVERS";
    case Response::kDb: return "DB";
    case Response::kResult: return "RESULT";
    case Response::kRows: return "ROWS";
    case Response::kEmpty: return "EMPTY";
    case Response::kFiles: return "FILES";
  }
  return "type " + std::to_string(type);
}

}  // namespace motion::cli::cluster
