// The query parameters of `motion serve`'s API (serve_params.h).
#include "serve_params.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

namespace motion::cli {

bool int_param(const ApiParams& p, const std::string& key, long lo, long hi, long fallback, long* out,
               ApiResponse* error) {
  auto it = p.find(key);
  if (it == p.end()) {
    *out = fallback;
    return true;
  }
  const std::string& s = it->second;
  long v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo || v > hi) {
    *error = api_error(400, key + " must be an integer " + std::to_string(lo) + ".." + std::to_string(hi));
    return false;
  }
  *out = v;
  return true;
}

bool number_param(const ApiParams& p, const std::string& key, double* out, bool* given, ApiResponse* error) {
  auto it = p.find(key);
  *given = it != p.end();
  if (!*given) return true;
  const std::string& s = it->second;
  double v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) {
    *error = api_error(400, key + " must be a finite number");
    return false;
  }
  *out = v;
  return true;
}

bool text_param(const ApiParams& p, const std::string& key, std::string* out, ApiResponse* error) {
  auto it = p.find(key);
  if (it == p.end() || it->second.empty()) {
    *error = api_error(400, key + " is required");
    return false;
  }
  *out = it->second;
  return true;
}

ApiResponse json_response(const nlohmann::json& j) {
  ApiResponse r;
  r.body = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

}  // namespace motion::cli
