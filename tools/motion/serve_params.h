// The query parameters of `motion serve`'s API (serve_api.h): each read whole and
// range-checked, or a 400 response that names it. Values are never spliced into SQL.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "serve_api.h"

namespace motion::cli {

// Parameter `key` as an integer in lo..hi (`fallback` when absent); false with a 400 in `error` otherwise.
bool int_param(const ApiParams& p, const std::string& key, long lo, long hi, long fallback, long* out,
               ApiResponse* error);
// Parameter `key` as a finite number (`*given` false when absent); false with a 400 otherwise.
bool number_param(const ApiParams& p, const std::string& key, double* out, bool* given, ApiResponse* error);
// Parameter `key` as a non-empty string; false with a 400 ("KEY is required") otherwise.
bool text_param(const ApiParams& p, const std::string& key, std::string* out, ApiResponse* error);
// A JSON response (invalid UTF-8 replaced).
ApiResponse json_response(const nlohmann::json& j);

}  // namespace motion::cli
