// The encode options as JSON (motion/encode_options_json.h). How it works:
// nlohmann-json parses the text (a parse callback records the top-level keys,
// which the parsed object would hold only once each); each member's value is
// converted to the OptionValue its option's kind takes, and the option table
// (motion/encode_option_table.h) checks and sets it.
#include "motion/encode_options_json.h"

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

#include "motion/json_writer.h"

namespace motion {
namespace {

using Json = nlohmann::ordered_json;

Status options_error(const std::string& what) { return Status(ErrorCode::kInvalidArgument, "options: " + what); }

// nlohmann's message less its "[json.exception...] parse error at line 1, column 18: " prefix.
std::string parse_message(const std::string& what) {
  const std::size_t column = what.find("column ");
  std::size_t from = column == std::string::npos ? std::string::npos : what.find(": ", column);
  if (from == std::string::npos) from = what.find("] ");
  return from == std::string::npos ? what : what.substr(from + 2);
}

// The length of the UTF-8 character at s[i], or 0 when the bytes there are
// not one (as strictly as Python's decoder: no overlong forms, no surrogates).
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80;  // the range of the second byte
  unsigned char hi = 0xBF;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    lo = c == 0xE0 ? 0xA0 : lo;
    hi = c == 0xED ? 0x9F : hi;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    lo = c == 0xF0 ? 0x90 : lo;
    hi = c == 0xF4 ? 0x8F : hi;
  }
  if (n == 0 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if (byte(i + k) < (k == 1 ? lo : 0x80) || byte(i + k) > (k == 1 ? hi : 0xBF)) return 0;
  }
  return n;
}

bool is_continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

// How many bytes the character led by `c` takes (1 for ASCII and for bytes that lead none).
std::size_t lead_length(char c) {
  const auto b = static_cast<unsigned char>(c);
  return b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : b >= 0xC0 ? 2 : 1;
}

// nlohmann quotes the token it was reading ("last read: '{<0xc3>'"), which can
// stop inside a multi-byte character: that character is completed from the
// input (`next`: the offset after the last byte read), and any byte that is
// still no part of a UTF-8 character is shown as \xNN, so that the message is
// valid UTF-8 (Python's sqlite3 decodes it, and raises UnicodeDecodeError on
// a bad byte instead of the OperationalError).
std::string whole_characters(std::string message, std::string_view json, std::size_t next) {
  const std::string opening = "last read: '";
  const std::size_t first = message.find(opening);
  if (first != std::string::npos) {
    const std::size_t token = first + opening.size();
    const std::size_t expected = message.rfind("'; expected ");
    std::size_t end = expected != std::string::npos && expected >= token ? expected : message.size() - 1;
    std::size_t lead = end;  // the first byte of the token's last character
    while (lead > token && end - lead < 3 && is_continuation(message[lead - 1])) --lead;
    if (lead > token) --lead;
    const std::size_t length = lead < end ? lead_length(message[lead]) : 0;
    while (end - lead < length && next < json.size() && is_continuation(json[next])) {
      message.insert(end++, 1, json[next++]);
    }
  }
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    const std::size_t n = utf8_length(message, i);
    if (n > 0) {
      out.append(message, i, n);
      i += n;
      continue;
    }
    static const char* hex = "0123456789ABCDEF";
    const auto c = static_cast<unsigned char>(message[i++]);
    out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
  }
  return out;
}

bool is_frame_pair(const Json& v) { return v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number(); }

// `v` as the OptionValue `option` takes; monostate when it has another shape.
OptionValue option_value(const EncodeOption& option, const Json& v) {
  switch (option.kind) {
    case OptionKind::kCodec:
      if (v.is_string()) return v.get<std::string>();
      break;
    case OptionKind::kSwitch:
      if (v.is_boolean()) return v.get<bool>();
      break;
    case OptionKind::kNumber:
    case OptionKind::kInteger:
      if (v.is_number()) return v.get<double>();
      break;
    case OptionKind::kNames:
      if (v.is_array() && std::all_of(v.begin(), v.end(), [](const Json& s) { return s.is_string(); })) {
        return v.get<std::vector<std::string>>();
      }
      break;
    case OptionKind::kIntegers:
      if (v.is_array() && std::all_of(v.begin(), v.end(), [](const Json& x) { return x.is_number(); })) {
        return v.get<std::vector<double>>();
      }
      break;
    case OptionKind::kFrameRanges:
      if (v.is_array() && std::all_of(v.begin(), v.end(), is_frame_pair)) {
        std::vector<std::pair<double, double>> ranges;
        for (const Json& p : v) ranges.emplace_back(p[0].get<double>(), p[1].get<double>());
        return ranges;
      }
      break;
  }
  return std::monostate();
}

// A key as JSON writes it: "a\u0000b" (a NUL would end the message where SQLite reads it).
std::string shown_key(const std::string& key) { return json_text(Json(key)); }

std::string known_keys() {
  std::string out;
  for (const EncodeOption& o : encode_option_table()) out += (out.empty() ? "" : ", ") + std::string(o.name);
  return out;
}

// `v` as JSON: whole numbers of integer options and frame ranges as integers.
Json to_json(const EncodeOption& option, const OptionValue& v) {
  if (const auto* d = std::get_if<double>(&v)) {
    return option.kind == OptionKind::kInteger ? Json(static_cast<std::int64_t>(*d)) : Json(*d);
  }
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* names = std::get_if<std::vector<std::string>>(&v)) return *names;
  if (const auto* numbers = std::get_if<std::vector<double>>(&v)) {
    Json out = Json::array();
    for (double x : *numbers) out.push_back(static_cast<std::int64_t>(x));
    return out;
  }
  Json ranges = Json::array();
  if (const auto* r = std::get_if<std::vector<std::pair<double, double>>>(&v)) {
    for (const auto& [a, b] : *r) ranges.push_back({static_cast<std::int64_t>(a), static_cast<std::int64_t>(b)});
  }
  return ranges;
}

}  // namespace

Status options_json_error(const OptionError& error) { return options_error(error.render(OptionSyntax::kJson)); }

StatusOr<EncodeOptions> parse_encode_options_json(std::string_view json) {
  std::vector<std::string> keys;  // of the top-level object, as given
  const Json::parser_callback_t record_keys = [&keys](int depth, Json::parse_event_t event, Json& parsed) {
    if (depth == 1 && event == Json::parse_event_t::key) keys.push_back(parsed.get<std::string>());
    return true;
  };
  Json root;
  try {
    root = Json::parse(json.begin(), json.end(), record_keys);
  } catch (const Json::parse_error& e) {
    return options_error("offset " + std::to_string(e.byte > 0 ? e.byte - 1 : 0) + ": " +
                         whole_characters(parse_message(e.what()), json, e.byte));
  } catch (const Json::exception& e) {
    return options_error(parse_message(e.what()));
  }
  if (!root.is_object()) return options_error(std::string("expected a JSON object, not ") + root.type_name());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (std::find(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(i), keys[i]) != keys.begin() + i) {
      return options_error(shown_key(keys[i]) + " is given twice");
    }
  }
  EncodeOptionSetter setter;
  for (const auto& [key, value] : root.items()) {
    const EncodeOption* option = find_encode_option(key);
    if (!option) return options_error("unknown key " + shown_key(key) + " (known: " + known_keys() + ")");
    if (std::optional<OptionError> e = setter.set(*option, option_value(*option, value))) return options_json_error(*e);
  }
  if (std::optional<OptionError> e = setter.finish()) return options_json_error(*e);
  return setter.options();
}

std::string encode_options_json(const EncodeOptions& options) {
  Json out = Json::object();
  for (const EncodeOption& o : encode_option_table()) {
    if (std::optional<OptionValue> v = encode_option_value(o, options)) out[o.name] = to_json(o, *v);
  }
  return json_text(out);
}

}  // namespace motion
