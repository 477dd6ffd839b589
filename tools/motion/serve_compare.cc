// The side-by-side mode of `motion serve` (docs/viewer.md): GET /api/error, the
// per-frame position error of a stored clip against a second stream.
#include <nlohmann/json.hpp>

#include "motion/codec.h"
#include "motion/metrics.h"
#include "serve_api.h"
#include "serve_params.h"

namespace motion::cli {

using nlohmann::json;

ApiResponse LibraryApi::error(const ApiParams& p) {
  ApiResponse failure;
  std::string name;
  if (!text_param(p, "name", &name, &failure)) return failure;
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
    if (!read_clip(self_, name, 0, kFullQuality, &a, &failure)) return failure;
    ApiResponse missing;
    if (!read_clip(*other, with, 0, kFullQuality, &b, &missing))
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
  return json_response(out);
}

}  // namespace motion::cli
