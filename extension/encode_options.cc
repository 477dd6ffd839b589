// motion_encode's options. How it works: a small JSON reader (RFC 8259, depth
// limited, every error naming its byte offset) builds a value tree; the keys
// are then checked one by one and copied into EncodeOptions. Keys whose
// EncodeOptions field this build's codec.h does not have yet (levels,
// roi_joints, roi_frames arrive with FKBC) are refused with a clear error.
#include "encode_options.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace motion::sql {
namespace {

constexpr int kMaxDepth = 16;

struct JsonMember;  // a key and its value; defined below (clang's libstdc++ refuses std::pair of an incomplete type)

struct JsonValue {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string text;
  std::vector<JsonValue> items;                            // kArray
  std::vector<JsonMember> members;                         // kObject, in input order
  std::size_t offset = 0;                                  // where the value starts
};

struct JsonMember {
  std::string key;
  JsonValue value;
};

class JsonReader {
 public:
  explicit JsonReader(std::string_view s) : s_(s) {}

  Status read_document(JsonValue* out) {
    MOTION_RETURN_IF_ERROR(read_value(out, 0));
    skip_space();
    if (pos_ != s_.size()) return error("unexpected text after the JSON value");
    return Status();
  }

 private:
  Status error(const std::string& what) const {
    return Status(ErrorCode::kInvalidArgument, "options: offset " + std::to_string(pos_) + ": " + what);
  }
  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r')) ++pos_;
  }
  bool literal(std::string_view word) {
    if (s_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  Status read_value(JsonValue* out, int depth) {
    skip_space();
    out->offset = pos_;
    if (pos_ >= s_.size()) return error("expected a JSON value, found the end");
    const char c = s_[pos_];
    if (c == '{' || c == '[') {
      if (depth >= kMaxDepth) return error("nested deeper than " + std::to_string(kMaxDepth) + " levels");
      return c == '{' ? read_object(out, depth) : read_array(out, depth);
    }
    if (c == '"') {
      out->kind = JsonValue::Kind::kString;
      return read_string(&out->text);
    }
    if (literal("true") || literal("false")) {
      out->kind = JsonValue::Kind::kBool;
      out->boolean = c == 't';
      return Status();
    }
    if (literal("null")) return Status();
    if (c == '-' || (c >= '0' && c <= '9')) return read_number(out);
    return error(std::string("expected a JSON value, found '") + c + "'");
  }

  Status read_object(JsonValue* out, int depth) {
    out->kind = JsonValue::Kind::kObject;
    ++pos_;
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == '}') {
      ++pos_;
      return Status();
    }
    for (;;) {
      skip_space();
      if (pos_ >= s_.size() || s_[pos_] != '"') return error("expected a key in double quotes");
      JsonMember member;
      MOTION_RETURN_IF_ERROR(read_string(&member.key));
      skip_space();
      if (pos_ >= s_.size() || s_[pos_] != ':') return error("expected ':' after the key");
      ++pos_;
      MOTION_RETURN_IF_ERROR(read_value(&member.value, depth + 1));
      out->members.push_back(std::move(member));
      skip_space();
      if (pos_ < s_.size() && s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < s_.size() && s_[pos_] == '}') {
        ++pos_;
        return Status();
      }
      return error("expected ',' or '}' in the object");
    }
  }

  Status read_array(JsonValue* out, int depth) {
    out->kind = JsonValue::Kind::kArray;
    ++pos_;
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == ']') {
      ++pos_;
      return Status();
    }
    for (;;) {
      JsonValue item;
      MOTION_RETURN_IF_ERROR(read_value(&item, depth + 1));
      out->items.push_back(std::move(item));
      skip_space();
      if (pos_ < s_.size() && s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < s_.size() && s_[pos_] == ']') {
        ++pos_;
        return Status();
      }
      return error("expected ',' or ']' in the array");
    }
  }

  Status read_number(JsonValue* out) {
    const std::size_t start = pos_;
    auto digits = [&] {
      const std::size_t from = pos_;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
      return pos_ > from;
    };
    if (s_[pos_] == '-') ++pos_;
    if (pos_ < s_.size() && s_[pos_] == '0') {
      ++pos_;
    } else if (!digits()) {
      return error("expected digits in the number");
    }
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      if (!digits()) return error("expected digits after '.'");
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
      if (!digits()) return error("expected digits in the exponent");
    }
    const auto r = std::from_chars(s_.data() + start, s_.data() + pos_, out->number);
    if (r.ec != std::errc() || !std::isfinite(out->number)) {
      pos_ = start;
      return error("number out of range");
    }
    out->kind = JsonValue::Kind::kNumber;
    return Status();
  }

  static void append_utf8(std::string* out, std::uint32_t cp) {
    if (cp < 0x80) {
      *out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      *out += static_cast<char>(0xC0 | (cp >> 6));
      *out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      *out += static_cast<char>(0xE0 | (cp >> 12));
      *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      *out += static_cast<char>(0xF0 | (cp >> 18));
      *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      *out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  Status read_hex4(std::uint32_t* out) {
    if (s_.size() - pos_ < 4) return error("expected four hex digits after \\u");
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i, ++pos_) {
      const char h = s_[pos_];
      const int d = h >= '0' && h <= '9'   ? h - '0'
                    : h >= 'a' && h <= 'f' ? h - 'a' + 10
                    : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                           : -1;
      if (d < 0) return error("expected a hex digit after \\u");
      v = v * 16 + static_cast<std::uint32_t>(d);
    }
    *out = v;
    return Status();
  }

  Status read_string(std::string* out) {
    ++pos_;  // the opening quote
    for (;;) {
      if (pos_ >= s_.size()) return error("unterminated string");
      const char c = s_[pos_];
      if (c == '"') {
        ++pos_;
        return Status();
      }
      if (static_cast<unsigned char>(c) < 0x20) return error("control character in a string");
      if (c != '\\') {
        *out += c;
        ++pos_;
        continue;
      }
      ++pos_;
      if (pos_ >= s_.size()) return error("unterminated string");
      const char e = s_[pos_++];
      switch (e) {
        case '"':
          *out += '"';
          break;
        case '\\':
          *out += '\\';
          break;
        case '/':
          *out += '/';
          break;
        case 'b':
          *out += '\b';
          break;
        case 'f':
          *out += '\f';
          break;
        case 'n':
          *out += '\n';
          break;
        case 'r':
          *out += '\r';
          break;
        case 't':
          *out += '\t';
          break;
        case 'u': {
          std::uint32_t cp = 0;
          MOTION_RETURN_IF_ERROR(read_hex4(&cp));
          if (cp >= 0xD800 && cp < 0xDC00) {
            std::uint32_t low = 0;
            if (!literal("\\u")) return error("expected a low surrogate \\u escape");
            MOTION_RETURN_IF_ERROR(read_hex4(&low));
            if (low < 0xDC00 || low >= 0xE000) return error("expected a low surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          } else if (cp >= 0xDC00 && cp < 0xE000) {
            return error("unpaired low surrogate");
          }
          append_utf8(out, cp);
          break;
        }
        default:
          --pos_;
          return error(std::string("unknown escape '\\") + e + "'");
      }
    }
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

Status bad_value(const std::string& key, const std::string& what) {
  return Status(ErrorCode::kInvalidArgument, "options: \"" + key + "\" " + what);
}

StatusOr<double> number_at_least(const std::string& key, const JsonValue& v, double least, bool strictly) {
  if (v.kind != JsonValue::Kind::kNumber || (strictly ? !(v.number > least) : !(v.number >= least))) {
    return bad_value(key, strictly ? "must be a positive number" : "must be a non-negative number");
  }
  return v.number;
}

StatusOr<int> integer_at_least(const std::string& key, const JsonValue& v, int least) {
  if (v.kind != JsonValue::Kind::kNumber || v.number != std::floor(v.number) || v.number < least ||
      v.number > std::numeric_limits<int>::max()) {
    return bad_value(key, "must be an integer >= " + std::to_string(least));
  }
  return static_cast<int>(v.number);
}

StatusOr<std::vector<std::string>> joint_names(const JsonValue& v) {
  std::vector<std::string> names;
  if (v.kind != JsonValue::Kind::kArray) return bad_value("roi_joints", "must be an array of joint names");
  for (const JsonValue& item : v.items) {
    if (item.kind != JsonValue::Kind::kString) return bad_value("roi_joints", "must be an array of joint names");
    names.push_back(item.text);
  }
  return names;
}

StatusOr<std::vector<std::pair<int, int>>> frame_ranges(const JsonValue& v) {
  const char* shape = "must be an array of [from, to] frame pairs (0-based, inclusive, from <= to)";
  std::vector<std::pair<int, int>> ranges;
  if (v.kind != JsonValue::Kind::kArray) return bad_value("roi_frames", shape);
  for (const JsonValue& pair : v.items) {
    if (pair.kind != JsonValue::Kind::kArray || pair.items.size() != 2) return bad_value("roi_frames", shape);
    StatusOr<int> a = integer_at_least("roi_frames", pair.items[0], 0);
    StatusOr<int> b = integer_at_least("roi_frames", pair.items[1], 0);
    if (!a.ok() || !b.ok() || *a > *b) return bad_value("roi_frames", shape);
    ranges.emplace_back(*a, *b);
  }
  return ranges;
}

Status apply_key(const std::string& key, const JsonValue& v, EncodeOptions* o, int* modes) {
  if (key == "codec") {
    if (v.kind != JsonValue::Kind::kString || !parse_codec_name(v.text, &o->codec)) {
      return bad_value(key, "must be one of \"spblf\", \"ikbp\", \"fkbc\"");
    }
  } else if (key == "lossless") {
    if (v.kind != JsonValue::Kind::kBool) return bad_value(key, "must be true or false");
    if (v.boolean) {
      o->mode = CodingMode::kLossless;
      ++*modes;
    }
  } else if (key == "max_error") {
    MOTION_ASSIGN_OR_RETURN(o->max_error, number_at_least(key, v, 0.0, true));
    o->mode = CodingMode::kMaxError;
    ++*modes;
  } else if (key == "step") {
    MOTION_ASSIGN_OR_RETURN(o->step, number_at_least(key, v, 0.0, true));
    o->mode = CodingMode::kStep;
    ++*modes;
  } else if (key == "shell") {
    MOTION_ASSIGN_OR_RETURN(o->shell, number_at_least(key, v, 0.0, false));
  } else if (key == "lambda") {
    MOTION_ASSIGN_OR_RETURN(o->lambda, number_at_least(key, v, 0.0, false));
  } else if (key == "segment") {
    MOTION_ASSIGN_OR_RETURN(o->segment, integer_at_least(key, v, 1));
  } else if (key == "levels") {
    MOTION_ASSIGN_OR_RETURN(o->levels, integer_at_least(key, v, 0));
  } else if (key == "roi_joints") {
    MOTION_ASSIGN_OR_RETURN(o->roi_joints, joint_names(v));
  } else if (key == "roi_frames") {
    MOTION_ASSIGN_OR_RETURN(o->roi_frames, frame_ranges(v));
  } else {
    return Status(ErrorCode::kInvalidArgument,
                  "options: unknown key \"" + key +
                      "\" (known: codec, lossless, max_error, step, segment, shell, lambda, levels, roi_joints, "
                      "roi_frames)");
  }
  return Status();
}

}  // namespace

StatusOr<EncodeOptions> parse_encode_options(std::string_view json) {
  JsonValue root;
  MOTION_RETURN_IF_ERROR(JsonReader(json).read_document(&root));
  if (root.kind != JsonValue::Kind::kObject) {
    return Status(ErrorCode::kInvalidArgument,
                  "options: offset " + std::to_string(root.offset) + ": expected a JSON object");
  }
  EncodeOptions o;
  int modes = 0;
  for (std::size_t i = 0; i < root.members.size(); ++i) {
    const std::string& key = root.members[i].key;
    for (std::size_t k = 0; k < i; ++k) {
      if (root.members[k].key == key) return bad_value(key, "is given twice");
    }
    MOTION_RETURN_IF_ERROR(apply_key(key, root.members[i].value, &o, &modes));
  }
  if (modes > 1) {
    return Status(ErrorCode::kInvalidArgument,
                  "options: give at most one of \"lossless\":true, \"max_error\", \"step\"");
  }
  return o;
}

}  // namespace motion::sql
