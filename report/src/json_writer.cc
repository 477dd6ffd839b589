// The reports' JSON text (motion/json_writer.h). How it works: JsonWriter keeps
// pointers to its open containers; only the innermost one grows while it is
// open, so the pointers into its ancestors stay valid. json_text walks the value.
#include "motion/json_writer.h"

#include <charconv>
#include <cmath>

namespace motion {
namespace {

void append_string(std::string_view s, std::string* out) {
  *out += '"';
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': *out += "\\\""; break;
      case '\\': *out += "\\\\"; break;
      case '\n': *out += "\\n"; break;
      case '\r': *out += "\\r"; break;
      case '\t': *out += "\\t"; break;
      default:
        if (c < 0x20) {
          static const char* hex = "0123456789abcdef";
          *out += "\\u00";
          *out += hex[c >> 4];
          *out += hex[c & 15];
        } else {
          *out += ch;
        }
    }
  }
  *out += '"';
}

void append(const nlohmann::ordered_json& v, std::string* out) {
  using Type = nlohmann::ordered_json::value_t;
  switch (v.type()) {
    case Type::object: {
      *out += '{';
      bool first = true;
      for (const auto& [k, item] : v.items()) {
        if (!first) *out += ',';
        first = false;
        append_string(k, out);
        *out += ':';
        append(item, out);
      }
      *out += '}';
      return;
    }
    case Type::array: {
      *out += '[';
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i > 0) *out += ',';
        append(v[i], out);
      }
      *out += ']';
      return;
    }
    case Type::string: append_string(v.get_ref<const std::string&>(), out); return;
    case Type::boolean: *out += v.get<bool>() ? "true" : "false"; return;
    case Type::number_integer: *out += std::to_string(v.get<std::int64_t>()); return;
    case Type::number_unsigned: *out += std::to_string(v.get<std::uint64_t>()); return;
    case Type::number_float: {
      const double d = v.get<double>();
      if (!std::isfinite(d)) break;
      char buf[32];
      const auto r = std::to_chars(buf, buf + sizeof buf, d);
      out->append(buf, r.ptr);
      return;
    }
    case Type::null:
    case Type::binary:
    case Type::discarded: break;
  }
  *out += "null";
}

}  // namespace

std::string json_text(const nlohmann::ordered_json& value) {
  std::string out;
  append(value, &out);
  return out;
}

nlohmann::ordered_json* JsonWriter::add(nlohmann::ordered_json v) {
  if (open_.empty()) {
    root_ = std::move(v);
    return &root_;
  }
  nlohmann::ordered_json& parent = *open_.back();
  if (parent.is_array()) {
    parent.push_back(std::move(v));
    return &parent.back();
  }
  return &(parent[key_] = std::move(v));
}

JsonWriter& JsonWriter::begin_object() {
  open_.push_back(add(nlohmann::ordered_json::object()));
  return *this;
}
JsonWriter& JsonWriter::begin_array() {
  open_.push_back(add(nlohmann::ordered_json::array()));
  return *this;
}
JsonWriter& JsonWriter::end_object() {
  open_.pop_back();
  return *this;
}
JsonWriter& JsonWriter::end_array() {
  open_.pop_back();
  return *this;
}
JsonWriter& JsonWriter::key(std::string_view k) {
  key_ = k;
  return *this;
}
JsonWriter& JsonWriter::value(std::string_view s) {
  add(std::string(s));
  return *this;
}
JsonWriter& JsonWriter::value(double d) {
  add(d);
  return *this;
}
JsonWriter& JsonWriter::value(std::int64_t i) {
  add(i);
  return *this;
}
JsonWriter& JsonWriter::value(bool b) {
  add(b);
  return *this;
}
JsonWriter& JsonWriter::null() {
  add(nullptr);
  return *this;
}

}  // namespace motion
