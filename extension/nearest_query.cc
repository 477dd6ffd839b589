#include "nearest_query.h"

#include <algorithm>
#include <array>

#include "library_lookup.h"
#include "motion/codec.h"

namespace motion::sql::nearest {
namespace {

constexpr const char* kFn = "motion_nearest";

Status bad(const std::string& what) { return Status(ErrorCode::kInvalidArgument, std::string(kFn) + ": " + what); }

StatusOr<int> k_of(sqlite3_value* k) {
  if (is_null(k)) return kDefaultK;
  StatusOr<int> v = int_arg(k, "k");
  if (!v.ok()) return bad(v.status().message());
  if (*v < 1 || *v > kMaxK) {
    return bad("k must be 1.." + std::to_string(kMaxK) + ", not " + std::to_string(*v));
  }
  return *v;
}

StatusOr<Exclusion> exclusion_of(sqlite3_value* v) {
  Exclusion ex;
  if (is_null(v)) return ex;
  if (sqlite3_value_type(v) == SQLITE_TEXT &&
      std::string(reinterpret_cast<const char*>(sqlite3_value_text(v))) == "clip") {
    ex.clip = true;
    return ex;
  }
  if (sqlite3_value_type(v) == SQLITE_INTEGER && sqlite3_value_int64(v) >= 0 && sqlite3_value_int64(v) <= (1 << 30)) {
    ex.window = static_cast<int>(sqlite3_value_int64(v));
    return ex;
  }
  return bad(std::string("exclude must be 'clip' (the query's clip) or a frame window 0..2^30 (its frames that near "
                         "the query frame), not ") +
             sql_type_name(sqlite3_value_type(v)));
}

Status frame_in(int frame, int frames, const std::string& what) {
  if (frame >= 0 && frame < frames) return Status();
  return bad("frame " + std::to_string(frame) + " is out of range: " + what + " has frames 0.." +
             std::to_string(frames - 1));
}

}  // namespace

std::vector<Hit> scan(const LibraryFeatures& f, const std::int16_t* query, int k, std::ptrdiff_t own, int own_frame,
                      const Exclusion& ex) {
  std::vector<Hit> heap;  // a max-heap of the best k so far
  heap.reserve(static_cast<std::size_t>(k));
  std::int32_t worst = INT32_MAX;
  for (std::size_t c = 0; c < f.clips.size(); ++c) {
    const ClipFeatures& clip = f.clips[c];
    if (!clip.has) continue;
    const bool mine = static_cast<std::ptrdiff_t>(c) == own;
    if (mine && ex.clip) continue;
    const std::int16_t* lanes = f.lanes.data() + clip.first * pose::kLanes;
    for (int fr = 0; fr < clip.frames; ++fr) {
      const std::int32_t d = pose::feature_distance(query, lanes + static_cast<std::size_t>(fr) * pose::kLanes);
      // Clips come by name and frames in order, so a later equal distance never wins a tie.
      if (heap.size() == static_cast<std::size_t>(k) && d >= worst) continue;
      if (mine && ex.window >= 0 && fr >= own_frame - ex.window && fr <= own_frame + ex.window) continue;
      const Hit h{d, c, fr};
      if (heap.size() < static_cast<std::size_t>(k)) {
        heap.push_back(h);
        std::push_heap(heap.begin(), heap.end());
      } else {
        std::pop_heap(heap.begin(), heap.end());
        heap.back() = h;
        std::push_heap(heap.begin(), heap.end());
      }
      if (heap.size() == static_cast<std::size_t>(k)) worst = heap.front().squared;
    }
  }
  std::sort_heap(heap.begin(), heap.end());
  return heap;
}

StatusOr<Result> nearest(sqlite3* db, Cache* cache, sqlite3_value* library, sqlite3_value* clip, sqlite3_value* frame,
                         sqlite3_value* k_value, sqlite3_value* exclude) {
  MOTION_ASSIGN_OR_RETURN(const std::string table, library_table_arg(db, library, kFn));
  const int clip_type = sqlite3_value_type(clip);
  if (clip_type != SQLITE_TEXT && clip_type != SQLITE_BLOB) {
    return bad(std::string("clip must be a clip's name (TEXT) or a motion stream (BLOB), not ") +
               sql_type_name(clip_type));
  }
  StatusOr<int> at = int_arg(frame, "frame");
  if (!at.ok()) return bad(at.status().message());
  MOTION_ASSIGN_OR_RETURN(const int k, k_of(k_value));
  MOTION_ASSIGN_OR_RETURN(const Exclusion ex, exclusion_of(exclude));
  Result out;
  MOTION_ASSIGN_OR_RETURN(out.features, cache->get(db, table));
  const LibraryFeatures& f = *out.features;
  std::array<std::int16_t, pose::kLanes> query{};
  std::ptrdiff_t own = -1;
  if (clip_type == SQLITE_TEXT) {
    const std::string name(reinterpret_cast<const char*>(sqlite3_value_text(clip)),
                           static_cast<std::size_t>(sqlite3_value_bytes(clip)));
    const auto it = f.by_name.find(name);
    if (it == f.by_name.end()) return bad("clip: no clip named '" + name + "' in " + table);
    own = static_cast<std::ptrdiff_t>(it->second);
    const ClipFeatures& c = f.clips[it->second];
    MOTION_RETURN_IF_ERROR(frame_in(*at, c.frames, "clip '" + name + "'"));
    if (!c.has) {
      return bad("clip: '" + name +
                 "' has no pose features: its skeleton's chain ends give no head, two hands and two feet "
                 "(motion_effectors(motion) says why)");
    }
    const std::int16_t* src = f.lanes.data() + (c.first + static_cast<std::size_t>(*at)) * pose::kLanes;
    std::copy(src, src + pose::kLanes, query.begin());
  } else {
    StatusOr<Bytes> bytes = stream_arg(clip, "motion_nearest: clip");
    if (!bytes.ok()) return bytes.status();
    StatusOr<Clip> decoded = decode_stream(bytes->data, bytes->size);
    if (!decoded.ok()) return bad("clip: " + decoded.status().message());
    MOTION_RETURN_IF_ERROR(frame_in(*at, decoded->frames, "the clip given as a stream"));
    StatusOr<pose::Features> qf = pose::compute_features(*decoded);
    if (!qf.ok()) return bad("clip: " + qf.status().message());
    std::vector<std::int16_t> lanes(static_cast<std::size_t>(qf->frames) * pose::kLanes);
    pose::expand_features(qf->q.data(), qf->frames, qf->frame_time, lanes.data());
    const auto from = lanes.begin() + static_cast<std::ptrdiff_t>(*at) * pose::kLanes;
    std::copy(from, from + pose::kLanes, query.begin());
  }
  out.hits = scan(f, query.data(), k, own, *at, ex);
  return out;
}

}  // namespace motion::sql::nearest
