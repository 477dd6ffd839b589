// The JSON text of the tools' and the extension's reports (motion_report).
//
//   nlohmann::ordered_json v = {{"frames", 120}, {"frame_time", 0.5}};
//   motion::json_text(v)  ->  {"frames":120,"frame_time":0.5}
//
//   JsonWriter j;  j.begin_object(); j.key("frames"); j.value(120); j.end_object();
//   j.str()  ->  {"frames":120}
//
// Values are nlohmann::ordered_json (keys stay in insertion order); JsonWriter
// builds one call by call. The text is compact and keeps the format the
// reports have always had, which nlohmann's dump() does not: doubles print in
// the shortest form that parses back to the same value (std::to_chars: 170,
// not 170.0; 1e-05), non-finite doubles as null; strings escape '"', '\\',
// \n, \r, \t and other control characters as \u00XX, and pass every other
// byte through as is (dump() would throw on a joint name that is not UTF-8).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace motion {

// `value` as compact JSON text, in the reports' format.
std::string json_text(const nlohmann::ordered_json& value);

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(double d);
  JsonWriter& value(std::int64_t i);
  JsonWriter& value(int i) { return value(static_cast<std::int64_t>(i)); }
  JsonWriter& value(bool b);
  JsonWriter& null();

  // The value built so far, and its text (json_text).
  const nlohmann::ordered_json& json() const { return root_; }
  std::string str() const { return json_text(root_); }

 private:
  nlohmann::ordered_json* add(nlohmann::ordered_json v);  // the value added
  nlohmann::ordered_json root_;
  std::vector<nlohmann::ordered_json*> open_;  // the open containers, innermost last
  std::string key_;                            // the key of the next value in an object
};

}  // namespace motion
