// The side-by-side mode of `motion serve` (docs/viewer.md): GET /api/error, the
// per-frame position error of a stored clip against a second stream.
#include <nlohmann/json.hpp>

#include "motion/codec.h"
#include "motion/metrics.h"
#include "serve_api.h"

namespace motion::cli {

using nlohmann::json;

ApiResponse LibraryApi::error(const ApiParams& p) {
  ApiResponse failure;
  auto name_it = p.find("name");
  if (name_it == p.end() || name_it->second.empty()) return api_error(400, "name is required");
  const std::string name = name_it->second;
  auto with_it = p.find("with");
  const std::string with = with_it == p.end() || with_it->second.empty() ? name : with_it->second;
  Library* other = nullptr;
  if (!source(p, compare_.db ? "compare" : "self", &other, &failure)) return failure;
  if (other == &self_ && with == name)
    return api_error(400, "with must name another clip of the library (or start motion serve with --compare DB)");
  std::string a;
  std::string b;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!read_clip(self_, name, 0, &a, &failure)) return failure;
    ApiResponse missing;
    if (!read_clip(*other, with, 0, &b, &missing))
      return missing.status == 404 ? api_error(404, "no clip named '" + with + "' in " + other->label) : missing;
  }
  StatusOr<Clip> stored = decode_stream(reinterpret_cast<const std::uint8_t*>(a.data()), a.size());
  if (!stored.ok()) return api_error(500, name + ": " + stored.status().message());
  StatusOr<Clip> second = decode_stream(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
  if (!second.ok()) return api_error(500, with + ": " + second.status().message());
  // The second stream is the reference (for example the lossless original); position
  // distances are symmetric, so the order only names the roles.
  StatusOr<ErrorReport> r = compare_clips(*second, *stored);
  if (!r.ok()) return api_error(409, name + " and " + with + ": " + r.status().message());
  const auto& nodes = stored->skeleton.nodes;
  json out{{"name", name},
           {"with", with},
           {"source", other == &self_ ? "self" : "compare"},
           {"frames", r->frames},
           {"nodes", nodes.size()},
           {"max_position_error", r->max_position_error},
           {"max_frame", r->max_frame},
           {"max_node", r->max_node >= 0 ? json(nodes[static_cast<std::size_t>(r->max_node)].name) : json(nullptr)},
           {"mean_position_error", r->mean_position_error},
           {"mean_angle_error", r->mean_angle_error},
           {"frame_max_position_error", r->frame_max_position_error},
           {"frame_mean_position_error", r->frame_mean_position_error},
           {"stream_bytes", {{"self", a.size()}, {"with", b.size()}}}};
  ApiResponse res;
  res.body = out.dump(-1, ' ', false, json::error_handler_t::replace);
  return res;
}

}  // namespace motion::cli
