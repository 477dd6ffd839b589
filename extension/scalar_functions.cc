// The extension's scalar functions (docs/sql.md):
//
//   SELECT motion_encode(readfile('walk.bvh'), '{"codec":"ikbp","max_error":0.1}');
//   SELECT motion_decode(m, 100, 199) FROM clips;          -- BVH text of frames 100..199
//   SELECT motion_preview(m, 2) FROM clips;                -- a stream at 1/4 of the rate
//   SELECT motion_preview(m, 3, 0) FROM clips;             -- 1/8 of the rate, quality layer 0
//   SELECT motion_info(m), motion_frames(m), motion_duration(m) FROM clips;
//
// How it works: each function reads its motion BLOB straight from SQLite's
// value (no copy), calls one codec function and copies the result into SQLite,
// after checking it against SQLITE_LIMIT_LENGTH. A NULL motion or BVH argument
// gives NULL; a NULL optional argument means "omitted". Every function is
// deterministic and innocuous.
#include <optional>
#include <string>

#include "motion/bvh.h"
#include "motion/bvh_precision.h"
#include "motion/codec.h"
#include "motion/encode_options_json.h"
#include "motion/info_json.h"
#include "sql_support.h"

namespace motion::sql {
namespace {

// motion_encode(bvh TEXT|BLOB [, options TEXT]) -> BLOB
void motion_encode_func(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
  guarded(ctx, [&] {
    if (is_null(argv[0])) return;
    StatusOr<Bytes> bvh = text_arg(argv[0], "motion_encode: bvh");
    if (!bvh.ok()) return result_status(ctx, bvh.status());
    EncodeOptions options;
    if (argc > 1 && !is_null(argv[1])) {
      StatusOr<Bytes> json = text_arg(argv[1], "motion_encode: options");
      if (!json.ok()) return result_status(ctx, json.status());
      StatusOr<EncodeOptions> parsed = parse_encode_options_json(as_text(*json));
      if (!parsed.ok()) return result_status(ctx, parsed.status());
      options = *parsed;
    }
    StatusOr<Clip> clip = parse_bvh(as_text(*bvh), "bvh");
    if (!clip.ok()) return result_status(ctx, clip.status());
    if (std::optional<OptionError> e = check_encode_options(options, &*clip)) {
      return result_status(ctx, options_json_error(*e));
    }
    StatusOr<std::vector<std::uint8_t>> stream = encode_clip(*clip, options);
    if (!stream.ok()) return result_status(ctx, stream.status());
    result_blob(ctx, *stream);
  });
}

// The header of a motion argument; on failure the error is set and false returned.
bool read_info(sqlite3_context* ctx, sqlite3_value* v, const char* what, Bytes* bytes, StreamInfo* info) {
  StatusOr<Bytes> b = stream_arg(v, what);
  if (!b.ok()) {
    result_status(ctx, b.status());
    return false;
  }
  StatusOr<StreamInfo> i = read_stream_info(b->data, b->size);
  if (!i.ok()) {
    result_status(ctx, i.status());
    return false;
  }
  *bytes = *b;
  *info = std::move(i).value();
  return true;
}

// The optional frame argument argv[index], or `fallback` when omitted or NULL.
bool optional_frame(sqlite3_context* ctx, int argc, sqlite3_value** argv, int index, const char* name, int fallback,
                    int* out) {
  *out = fallback;
  if (argc <= index || is_null(argv[index])) return true;
  StatusOr<int> v = int_arg(argv[index], name);
  if (!v.ok()) {
    result_status(ctx, v.status());
    return false;
  }
  *out = *v;
  return true;
}

// The fewest bytes of BVH text `frames` x `channels` values take (a digit and
// a separator each): checked before decoding, so that a small stream cannot
// make SQLite's memory grow past the connection's length limit.
std::size_t least_bvh_bytes(int frames, int channels) {
  return static_cast<std::size_t>(frames) * static_cast<std::size_t>(channels) * 2;
}

// motion_decode(m [, from [, to [, precision]]]) -> BVH TEXT of frames
// from..to (0-based, inclusive); precision: decimals 0..15 for every value,
// NULL or absent: the stream's own (motion/bvh_precision.h).
void motion_decode_func(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
  guarded(ctx, [&] {
    if (is_null(argv[0])) return;
    Bytes m;
    StreamInfo info;
    if (!read_info(ctx, argv[0], "motion_decode: m", &m, &info)) return;
    int from = 0;
    int to = 0;
    int precision = kExactDecimals;
    if (!optional_frame(ctx, argc, argv, 1, "motion_decode: from", 0, &from) ||
        !optional_frame(ctx, argc, argv, 2, "motion_decode: to", info.frames - 1, &to) ||
        !optional_frame(ctx, argc, argv, 3, "motion_decode: precision", kExactDecimals, &precision)) {
      return;
    }
    const bool fixed = argc > 3 && !is_null(argv[3]);
    if (fixed && (precision < 0 || precision > kMaxPrintDecimals)) {
      return result_status(ctx, Status(ErrorCode::kInvalidArgument,
                                       "motion_decode: precision must be 0.." + std::to_string(kMaxPrintDecimals) +
                                           " decimals or NULL, not " + std::to_string(precision)));
    }
    if (from >= 0 && to >= from && to < info.frames) {
      Status fits = check_length(sqlite3_context_db_handle(ctx),
                                 least_bvh_bytes(to - from + 1, info.skeleton.channel_count()), "the decoded BVH text");
      if (!fits.ok()) return result_status(ctx, fits);
    }
    StatusOr<Clip> clip = decode_stream_range(m.data, m.size, from, to);
    if (!clip.ok()) return result_status(ctx, clip.status());
    result_text(ctx, format_bvh(*clip, fixed ? fixed_precision(precision) : stream_precision(info, *clip)));
  });
}

// motion_preview(m, level [, layer]) -> BLOB: the clip at 1/2^level of the
// frame rate (and, of a layered stream, its quality layers 0..layer only).
void motion_preview_func(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
  guarded(ctx, [&] {
    if (is_null(argv[0]) || is_null(argv[1])) return;
    StatusOr<Bytes> m = stream_arg(argv[0], "motion_preview: m");
    if (!m.ok()) return result_status(ctx, m.status());
    StatusOr<int> level = int_arg(argv[1], "motion_preview: level");
    if (!level.ok()) return result_status(ctx, level.status());
    int layer = kFullQuality;
    if (argc > 2 && !is_null(argv[2])) {
      StatusOr<int> given = int_arg(argv[2], "motion_preview: layer");
      if (!given.ok()) return result_status(ctx, given.status());
      if (*given < 0) {
        return result_status(ctx, Status(ErrorCode::kInvalidArgument,
                                         "motion_preview: layer must be 0 or more, not " + std::to_string(*given)));
      }
      layer = *given;
    }
    StatusOr<std::vector<std::uint8_t>> preview = preview_stream(m->data, m->size, *level, layer);
    if (!preview.ok()) return result_status(ctx, preview.status());
    result_blob(ctx, *preview);
  });
}

// True when a BLOB holds BVH text rather than a stream (readfile() gives BLOBs).
bool looks_like_bvh(const Bytes& b) {
  std::string_view s = as_text(b);
  const std::size_t start = s.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  return start != std::string_view::npos && s.substr(start, 9) == "HIERARCHY";
}

// motion_info(m) -> JSON TEXT, the object `motion info` prints (for a stream,
// or for BVH text given as TEXT or as a BLOB starting with HIERARCHY).
void motion_info_func(sqlite3_context* ctx, int /*argc*/, sqlite3_value** argv) {
  guarded(ctx, [&] {
    if (is_null(argv[0])) return;
    StatusOr<Bytes> m = stream_arg(argv[0], "motion_info: m");
    if (!m.ok()) return result_status(ctx, m.status());
    if (sqlite3_value_type(argv[0]) == SQLITE_TEXT || looks_like_bvh(*m)) {
      StatusOr<Clip> clip = parse_bvh(as_text(*m), "bvh");
      if (!clip.ok()) return result_status(ctx, clip.status());
      return result_text(ctx, clip_info_json(*clip));
    }
    StatusOr<StreamInfo> info = read_stream_info(m->data, m->size);
    if (!info.ok()) return result_status(ctx, info.status());
    result_text(ctx, stream_info_json(*info));
  });
}

// The one-number header functions: motion_frames(m) and the like.
struct HeaderField {
  const char* name;
  void (*result)(sqlite3_context* ctx, const StreamInfo& info);
};

const HeaderField kHeaderFields[] = {
    {"motion_frames", [](sqlite3_context* ctx, const StreamInfo& i) { sqlite3_result_int(ctx, i.frames); }},
    {"motion_frame_time", [](sqlite3_context* ctx, const StreamInfo& i) { sqlite3_result_double(ctx, i.frame_time); }},
    {"motion_duration",
     [](sqlite3_context* ctx, const StreamInfo& i) { sqlite3_result_double(ctx, i.frames * i.frame_time); }},
    {"motion_joint_count",
     [](sqlite3_context* ctx, const StreamInfo& i) { sqlite3_result_int(ctx, i.skeleton.joint_count()); }},
    {"motion_codec", [](sqlite3_context* ctx,
                        const StreamInfo& i) { sqlite3_result_text(ctx, codec_name(i.codec), -1, SQLITE_STATIC); }},
};

void header_field_func(sqlite3_context* ctx, int /*argc*/, sqlite3_value** argv) {
  guarded(ctx, [&] {
    if (is_null(argv[0])) return;
    const auto* field = static_cast<const HeaderField*>(sqlite3_user_data(ctx));
    const std::string what = std::string(field->name) + ": m";
    Bytes m;
    StreamInfo info;
    if (!read_info(ctx, argv[0], what.c_str(), &m, &info)) return;
    field->result(ctx, info);
  });
}

using ScalarFunc = void (*)(sqlite3_context*, int, sqlite3_value**);

int create(sqlite3* db, const char* name, int min_args, int max_args, ScalarFunc func, void* user_data = nullptr) {
  for (int n = min_args; n <= max_args; ++n) {
    const int rc = sqlite3_create_function_v2(db, name, n, kPureFunction, user_data, func, nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) return rc;
  }
  return SQLITE_OK;
}

}  // namespace

int register_scalar_functions(sqlite3* db) {
  int rc = create(db, "motion_encode", 1, 2, motion_encode_func);
  if (rc == SQLITE_OK) rc = create(db, "motion_decode", 1, 4, motion_decode_func);
  if (rc == SQLITE_OK) rc = create(db, "motion_preview", 2, 3, motion_preview_func);
  if (rc == SQLITE_OK) rc = create(db, "motion_info", 1, 1, motion_info_func);
  for (const HeaderField& f : kHeaderFields) {
    if (rc == SQLITE_OK) rc = create(db, f.name, 1, 1, header_field_func, const_cast<HeaderField*>(&f));
  }
  return rc;
}

}  // namespace motion::sql
